// The optimizer conformance suite passes a well-behaved toy optimizer and catches
// each deliberately broken variant with the check that names its fault.
#include <doctest/doctest.h>

#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <string>

#include "ho2/ad/parameter_set.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/conformance.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/rng.hpp"

namespace {

struct Faults {
  bool nan_metric = false;
  bool wrong_name = false;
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

  ho2::Metrics step(const ho2::SegmentBatch& batch) override {
    static int calls = 0;  // shared by every instance: what the nondeterministic fault reads
    ++steps_;
    double noise = rng_.normal() + batch.actions.sum();
    if (faults_.nondeterministic) noise += ++calls;
    if (!faults_.frozen)
      for (ho2::Parameter& p : context_.policy->parameters()) p.value.array() += static_cast<float>(1e-3 * noise);
    ho2::Metrics m;
    for (const char* name : ho2::kOptimizerMetricNames) m.emplace_back(name, noise + static_cast<double>(steps_));
    if (faults_.nan_metric) m[3].second = std::numeric_limits<double>::quiet_NaN();
    if (faults_.wrong_name) m[1].first = "loss";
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
    CHECK(report.checks.size() == 5);
  }
}

TEST_CASE("each broken optimizer fails the check that names its fault") {
  CHECK_FALSE(passed(run({.nan_metric = true}), "metrics"));
  CHECK_FALSE(passed(run({.wrong_name = true}), "metrics"));
  CHECK_FALSE(passed(run({.frozen = true}), "policy_changes"));
  CHECK_FALSE(passed(run({.nondeterministic = true}), "determinism"));
  CHECK_FALSE(passed(run({.forgetful = true}), "save_load"));
  CHECK_FALSE(passed(run({.lenient = true}), "load_rejects_truncated"));
  // and nothing else breaks for a single fault
  const auto frozen = run({.frozen = true});
  CHECK(passed(frozen, "metrics"));
  CHECK(passed(frozen, "determinism"));
  CHECK(passed(frozen, "save_load"));
}
