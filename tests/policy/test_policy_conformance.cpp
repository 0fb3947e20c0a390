// The policy conformance suite passes a correct head and fails deliberately
// broken local heads.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "ho2/ad/ops.hpp"
#include "ho2/conformance.hpp"
#include "ho2/options/network_policy_head.hpp"

namespace ho2 {
namespace {

OptionNetworkConfig small_config() {
  OptionNetworkConfig c;
  c.torso = {16, 16};
  c.num_options = 3;
  c.multi_task_heads = true;
  return c;
}

// A correct head with one flaw switched on.
enum class Flaw { None, NanStddev, IgnoresSeed, DeadParameter, MissingController, TaskFromFirstRow };

class FlawedHead final : public PolicyHead {
 public:
  FlawedHead(Flaw flaw, std::uint64_t seed)
      : flaw_(flaw), inner_(small_config(), policy_conformance_env(), flaw == Flaw::IgnoresSeed ? 7 : seed) {
    if (flaw == Flaw::DeadParameter) inner_.parameters().add("unused", 2, 2);
  }
  PolicyOutput forward(Tape& tape, const Matrix& obs, std::span<const int> task) override {
    std::vector<int> tasks(task.begin(), task.end());
    if (flaw_ == Flaw::TaskFromFirstRow && !tasks.empty()) std::fill(tasks.begin(), tasks.end(), tasks[0]);
    PolicyOutput p = inner_.forward(tape, obs, tasks);
    if (flaw_ == Flaw::NanStddev) p.stddev = p.stddev * std::numeric_limits<float>::quiet_NaN();
    if (flaw_ == Flaw::MissingController) p.controller_logits.reset();
    return p;
  }
  ParameterSet& parameters() override { return inner_.parameters(); }
  int num_options() const override { return inner_.num_options(); }

 private:
  Flaw flaw_;
  NetworkPolicyHead inner_;
};

ConformanceReport suite(Flaw flaw) {
  return check_policy_head([flaw](std::uint64_t seed) { return make_local<PolicyHead>(new FlawedHead(flaw, seed)); },
                           policy_conformance_env());
}

bool failed(const ConformanceReport& r, const std::string& check) {
  for (const auto& c : r.checks)
    if (c.name == check) return !c.passed;
  FAIL("no check named " << check);
  return false;
}

}  // namespace

TEST_CASE("policy conformance passes a correct head") {
  const ConformanceReport r = suite(Flaw::None);
  for (const auto& c : r.checks) {
    INFO(c.name << ": " << c.detail);
    CHECK(c.passed);
  }
  CHECK(r.passed());
}

TEST_CASE("policy conformance catches broken heads") {
  CHECK(failed(suite(Flaw::NanStddev), "finite_positive_stddev"));
  CHECK(failed(suite(Flaw::IgnoresSeed), "determinism"));
  CHECK(failed(suite(Flaw::DeadParameter), "gradient_reaches_parameters"));
  CHECK(failed(suite(Flaw::MissingController), "logit_presence"));
  CHECK(failed(suite(Flaw::TaskFromFirstRow), "per_row_tasks"));
}

}  // namespace ho2
