#pragma once
// MixturePolicy: the RHPO mixture pi(a | s) = sum_o pi_C(o | s) pi_L(a | s, o), K Gaussian components and a categorical
// controller, no terminations (beta == 1: no temporal link).
#include "ho2/options/network_policy_head.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class MixturePolicy final : public NetworkPolicyHead {
 public:
  MixturePolicy(const Settings& settings, const EnvSpec& env, std::uint64_t seed);
};

}  // namespace ho2
