// The optimizer conformance suite passes a well-behaved toy optimizer and catches
// each deliberately broken variant with the check that names its fault.
#include <doctest/doctest.h>

#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "ho2/ad/parameter_set.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/conformance.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/rng.hpp"

namespace {

struct Faults {
  bool nan_metric = false;
  bool wrong_name = false;        // step() returns a name it never declared
  bool extra_metric = false;      // step() returns one metric more than declared
  bool duplicate_name = false;    // declares a name twice (and returns it twice)
  bool order_changes = false;     // swaps two metrics on every second step
  bool none_declared = false;     // declares (and returns) nothing
  bool bad_column_name = false;   // declares "Loss-Total"
  bool no_meaning = false;        // declares a metric with an empty meaning
  bool frozen = false;            // never changes the policy
  bool nondeterministic = false;  // depends on a process-wide counter
  bool forgetful = false;         // does not save its RNG
  bool lenient = false;           // accepts truncated streams
};

// Moves every policy parameter by a seeded random amount; its state (step count,
// RNG) round-trips through save/load unless a fault says otherwise.
class ToyOptimizer final : public ho2::Optimizer {
 public:
  ToyOptimizer(const ho2::OptimizerContext& c, Faults f) : context_(c), rng_(c.seed), faults_(f) {}

  std::vector<ho2::MetricInfo> metric_info() const override {
    if (faults_.none_declared) return {};
    std::vector<ho2::MetricInfo> info = {{"toy_loss", "the noise of the step plus the step count"},
                                         {"toy_noise", "the noise the parameters moved by"},
                                         {"steps", "learner steps so far"}};
    if (faults_.duplicate_name) info[2].name = "toy_loss";
    if (faults_.bad_column_name) info[0].name = "Loss-Total";
    if (faults_.no_meaning) info[1].meaning.clear();
    return info;
  }

  ho2::Metrics step(const ho2::SegmentBatch& batch) override {
    static int calls = 0;  // shared by every instance: what the nondeterministic fault reads
    ++steps_;
    double noise = rng_.normal() + batch.actions.sum();
    if (faults_.nondeterministic) noise += ++calls;
    if (!faults_.frozen)
      for (ho2::Parameter& p : context_.policy->parameters()) p.value.array() += static_cast<float>(1e-3 * noise);
    const double values[] = {noise + static_cast<double>(steps_), noise, static_cast<double>(steps_)};
    ho2::Metrics m;
    const std::vector<ho2::MetricInfo> info = metric_info();
    for (std::size_t i = 0; i < info.size(); ++i) m.emplace_back(info[i].name, values[i]);
    if (faults_.nan_metric) m[1].second = std::numeric_limits<double>::quiet_NaN();
    if (faults_.wrong_name) m[1].first = "loss";
    if (faults_.extra_metric) m.emplace_back("toy_extra", 0.0);
    if (faults_.order_changes && steps_ % 2 == 0) std::swap(m[0], m[1]);
    return m;
  }

  void save(std::ostream& out) const override {
    out.write(reinterpret_cast<const char*>(&steps_), sizeof steps_);
    if (faults_.forgetful) return;
    const auto s = rng_.state();
    out.write(reinterpret_cast<const char*>(s.data()), sizeof s);
  }

  void load(std::istream& in) override {
    std::int64_t steps = 0;
    std::array<std::uint64_t, 4> s{};
    in.read(reinterpret_cast<char*>(&steps), sizeof steps);
    if (!faults_.forgetful) in.read(reinterpret_cast<char*>(s.data()), sizeof s);
    if (!in && !faults_.lenient) throw ho2::SerializationError("toy: truncated");
    steps_ = steps;
    if (!faults_.forgetful && in) rng_.set_state(s);
  }

 private:
  ho2::OptimizerContext context_;
  ho2::Rng rng_;
  Faults faults_;
  std::int64_t steps_ = 0;
};

ho2::ConformanceReport run(Faults f, ho2::OptimizerConformanceOptions options = {}) {
  return ho2::check_optimizer(
      [f](const ho2::OptimizerContext& c) { return ho2::make_local<ho2::Optimizer>(new ToyOptimizer(c, f)); }, options);
}

bool passed(const ho2::ConformanceReport& r, const std::string& check) {
  for (const auto& c : r.checks)
    if (c.name == check) return c.passed;
  FAIL("no check named " << check);
  return false;
}

std::string summary(const ho2::ConformanceReport& r) {
  std::string s;
  for (const auto& c : r.checks) s += c.name + ": " + (c.passed ? "pass" : "FAIL") + " (" + c.detail + ")\n";
  return s;
}

}  // namespace

TEST_CASE("a well-behaved optimizer passes every check") {
  for (int k : {1, 3}) {
    ho2::OptimizerConformanceOptions o;
    o.num_options = k;
    o.controller = k > 1;
    o.terminations = k > 1;
    const auto report = run({}, o);
    INFO(summary(report));
    CHECK(report.passed());
    CHECK(report.checks.size() == 9);
  }
}

TEST_CASE("each broken optimizer fails the check that names its fault") {
  // (the metrics faults: the next test case)
  CHECK_FALSE(passed(run({.frozen = true}), "policy_changes"));
  CHECK_FALSE(passed(run({.nondeterministic = true}), "determinism"));
  CHECK_FALSE(passed(run({.forgetful = true}), "save_load"));
  CHECK_FALSE(passed(run({.lenient = true}), "load_rejects_truncated"));
  // and nothing else breaks for a single fault
  const auto frozen = run({.frozen = true});
  CHECK(passed(frozen, "metrics_match_declaration"));
  CHECK(passed(frozen, "metrics_finite"));
  CHECK(passed(frozen, "determinism"));
  CHECK(passed(frozen, "save_load"));
}

TEST_CASE("each metrics fault fails its own check only") {
  struct Case {
    Faults faults;
    const char* check;
  };
  const Case cases[] = {{{.nan_metric = true}, "metrics_finite"},
                        {{.wrong_name = true}, "metrics_match_declaration"},
                        {{.extra_metric = true}, "metrics_match_declaration"},
                        {{.order_changes = true}, "metrics_match_declaration"},
                        {{.duplicate_name = true}, "metric_names_unique"},
                        {{.none_declared = true}, "metrics_declared"},
                        {{.bad_column_name = true}, "metric_names_valid"},
                        {{.no_meaning = true}, "metric_names_valid"}};
  for (const Case& c : cases) {
    const auto report = run(c.faults);
    INFO(c.check << "\n" << summary(report));
    for (const auto& check : report.checks)
      if (check.name != c.check) CHECK_MESSAGE(check.passed, check.name);
    CHECK_FALSE(passed(report, c.check));
  }
}
