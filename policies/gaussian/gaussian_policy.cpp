#include "gaussian_policy.hpp"

#include "ho2/options/network_settings.hpp"

namespace ho2 {

GaussianPolicy::GaussianPolicy(const Settings& settings, const EnvSpec& env, std::uint64_t seed)
    : NetworkPolicyHead(policy_settings::network_config(settings, false, false), env, seed) {}

}  // namespace ho2
