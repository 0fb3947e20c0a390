// The options policy head built from its declared defaults: the policy conformance
// suite, and the parts this head has.
#include <doctest/doctest.h>

#include "../options_policy.hpp"
#include "../options_settings.hpp"
#include "ho2/conformance.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/plugin_loader.hpp"

namespace ho2 {
namespace {

Settings settings(const std::vector<std::string>& assignments = {}) {
  return resolve_settings(make_schema(std::data(kOptionPolicySettings), std::size(kOptionPolicySettings)), "policy",
                          assignments);
}

}  // namespace

TEST_CASE("options head passes the policy conformance suite") {
  for (const std::vector<std::string>& overrides :
       {std::vector<std::string>{}, std::vector<std::string>{"head=[8]", "torso=[16]"},
        std::vector<std::string>{"multi_task_heads=true", "head=[8]", "controller_groups=[\"task\"]"}}) {
    const Settings s = settings(overrides);
    const ConformanceReport r = check_policy_head(
        [&](std::uint64_t seed) { return make_local<PolicyHead>(new OptionPolicy(s, policy_conformance_env(), seed)); },
        policy_conformance_env());
    for (const auto& c : r.checks) {
      INFO(c.name << ": " << c.detail);
      CHECK(c.passed);
    }
  }
}

TEST_CASE("options head outputs K = 4 and its parts") {
  OptionPolicy head(settings(), policy_conformance_env(), 1);
  CHECK(head.num_options() == 4);
  Tape tape;
  const Matrix obs = Matrix::Zero(3, policy_conformance_env().observation_size);
  const PolicyOutput p = head.forward(tape, obs, {});
  CHECK(p.mean.cols() == 4 * 2);
  REQUIRE(p.controller_logits);
  REQUIRE(p.termination_logits);
  CHECK(p.termination_logits->cols() == 4);
}

}  // namespace ho2
