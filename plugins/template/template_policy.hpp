#pragma once
// Start here for a policy head: a linear Gaussian policy (K = 1, the flat MPO case).
//
// mean(s) = s W_task + b_task, one linear head per task of the EnvSpec (row r uses
// the head of task[r]); stddev = exp(log_stddev), one learned state-independent scale
// per action dimension. A flat policy outputs neither controller nor termination
// logits. Every learnable tensor lives in the ParameterSet, which is what optimizers
// update, target networks copy and checkpoints store.
#include <array>
#include <cstdint>
#include <span>

#include "ho2/abi.hpp"
#include "ho2/ad/modules.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/env_spec.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

inline constexpr std::array<SettingSpec, 1> kTemplatePolicySettings = {{
    {"init_stddev", SettingType::Float, "0.5", 1.0e-3, 10.0, "initial standard deviation of every action dimension",
     nullptr},
}};

class TemplatePolicy final : public PolicyHead {
 public:
  TemplatePolicy(const Settings& settings, const EnvSpec& env, std::uint64_t seed);

  PolicyOutput forward(Tape& tape, const Matrix& observation, std::span<const int> task) override;
  ParameterSet& parameters() override { return params_; }
  int num_options() const override { return 1; }

 private:
  ParameterSet params_;  // declared first: the modules below register into it
  int observation_size_;
  int action_size_;
  MultiHeadLinear mean_;
  Parameter& log_stddev_;  // 1 x action_size
};

}  // namespace ho2
