// The gaussian policy head built from its declared defaults: the policy conformance
// suite, and the parts this head has.
#include <doctest/doctest.h>

#include "../gaussian_policy.hpp"
#include "../gaussian_settings.hpp"
#include "ho2/conformance.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/plugin_loader.hpp"

namespace ho2 {
namespace {

Settings settings(const std::vector<std::string>& assignments = {}) {
  return resolve_settings(make_schema(std::data(kGaussianPolicySettings), std::size(kGaussianPolicySettings)), "policy",
                          assignments);
}

}  // namespace

TEST_CASE("gaussian head passes the policy conformance suite") {
  for (const std::vector<std::string>& overrides :
       {std::vector<std::string>{}, std::vector<std::string>{"head=[8]", "torso=[16]"}}) {
    const Settings s = settings(overrides);
    const ConformanceReport r = check_policy_head(
        [&](std::uint64_t seed) {
          return make_local<PolicyHead>(new GaussianPolicy(s, policy_conformance_env(), seed));
        },
        policy_conformance_env());
    for (const auto& c : r.checks) {
      INFO(c.name << ": " << c.detail);
      CHECK(c.passed);
    }
  }
}

TEST_CASE("gaussian head outputs K = 1 and its parts") {
  GaussianPolicy head(settings(), policy_conformance_env(), 1);
  CHECK(head.num_options() == 1);
  Tape tape;
  const Matrix obs = Matrix::Zero(3, policy_conformance_env().observation_size);
  const PolicyOutput p = head.forward(tape, obs, {});
  CHECK(p.mean.cols() == 1 * 2);
  CHECK_FALSE(p.controller_logits);
  CHECK_FALSE(p.termination_logits);
}

}  // namespace ho2
