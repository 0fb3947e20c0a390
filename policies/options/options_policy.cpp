#include "options_policy.hpp"

#include "ho2/options/network_settings.hpp"

namespace ho2 {

OptionPolicy::OptionPolicy(const Settings& settings, const EnvSpec& env, std::uint64_t seed)
    : NetworkPolicyHead(policy_settings::network_config(settings, true, true), env, seed) {}

}  // namespace ho2
