#include "mpo_settings.hpp"

namespace ho2::mpo {
namespace {

std::vector<int> widths(const std::vector<std::int64_t>& list) { return {list.begin(), list.end()}; }

CriticTarget critic_target(const std::string& name) {
  if (name == "nstep") return CriticTarget::NStep;
  if (name == "retrace") return CriticTarget::Retrace;
  return CriticTarget::Td0;  // the schema admits only td0|nstep|retrace
}

}  // namespace

MpoConfig read_mpo_config(const Settings& s) {
  MpoConfig c;
  c.epsilon = s.get_float("epsilon");
  c.epsilon_mu = s.get_float("epsilon_mu");
  c.epsilon_sigma = s.get_float("epsilon_sigma");
  c.epsilon_alpha = s.get_float("epsilon_alpha");
  c.epsilon_t = s.get_float("epsilon_t");
  c.action_samples = static_cast<int>(s.get_int("action_samples"));
  c.gamma = s.get_float("gamma");
  c.reward_scale = s.get_float("reward_scale");
  c.policy_learning_rate = s.get_float("policy_learning_rate");
  c.critic_learning_rate = s.get_float("critic_learning_rate");
  c.dual_learning_rate = s.get_float("dual_learning_rate");
  c.max_grad_norm = s.get_float("max_grad_norm");
  c.target_period = s.get_int("target_period");
  c.critic_torso = widths(s.get_int_list("critic_torso"));
  c.critic_head = widths(s.get_int_list("critic_head"));
  c.critic_conv = {widths(s.get_int_list("critic_conv_channels")), widths(s.get_int_list("critic_conv_kernels")),
                   widths(s.get_int_list("critic_conv_strides"))};
  c.critic_target = critic_target(s.get_string("critic_target"));
  c.n_step = static_cast<int>(s.get_int("n_step"));
  c.retrace_lambda = s.get_float("retrace_lambda");
  c.initial_temperature = s.get_float("initial_temperature");
  c.initial_dual_mean = s.get_float("initial_dual_mean");
  c.initial_dual_cov = s.get_float("initial_dual_cov");
  c.initial_dual_controller = s.get_float("initial_dual_controller");
  c.initial_dual_termination = s.get_float("initial_dual_termination");
  c.action_penalty = s.get_bool("action_penalty");
  c.epsilon_penalty = s.get_float("epsilon_penalty");
  return c;
}

}  // namespace ho2::mpo
