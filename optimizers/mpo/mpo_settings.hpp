#pragma once
// The settings of the `mpo` optimizer. Defaults are the OpenAI-gym values of the
// HO2 paper's Table 3 (multi-task domains override them as in Table 4); the dual and trace
// choices follow the public MPO implementations (docs/algorithm.md, "MPO update").
#include <cstdint>
#include <string>
#include <vector>

#include "ho2/abi.hpp"
#include "ho2/ad/conv_torso.hpp"
#include "ho2/settings.hpp"

namespace ho2::mpo {

inline constexpr double kNoMax = 1e12;

inline constexpr SettingSpec kMpoSettings[] = {
    {"epsilon", SettingType::Float, "0.1", 1e-6, 100.0, "E-step KL bound epsilon of the temperature dual (HO2 paper, Eq. 15)", nullptr},
    {"epsilon_mu", SettingType::Float, "5e-4", 1e-9, 100.0, "trust region of the Gaussian means, decoupled T_L (Eq. 16)", nullptr},
    {"epsilon_sigma", SettingType::Float, "5e-5", 1e-9, 100.0, "trust region of the Gaussian stddevs, decoupled T_L (Eq. 16)", nullptr},
    {"epsilon_alpha", SettingType::Float, "1e-4", 1e-9, 100.0, "trust region T_H of the categorical option posterior (Eq. 16)", nullptr},
    {"epsilon_t", SettingType::Float, "1e-4", 1e-9, 100.0, "trust region T_T of the termination Bernoullis (Eq. 16)", nullptr},
    {"action_samples", SettingType::Int, "20", 1, 4096, "N: (option, action) samples per state in the E-step", nullptr},
    {"gamma", SettingType::Float, "0.99", 0.0, 1.0, "discount factor", nullptr},
    {"reward_scale", SettingType::Float, "1.0", 1e-9, kNoMax, "factor on every reward before the critic sees it (Q is learned in scaled units)", nullptr},
    {"policy_learning_rate", SettingType::Float, "3e-4", 0.0, 1.0, "Adam learning rate of the policy", nullptr},
    {"critic_learning_rate", SettingType::Float, "3e-4", 0.0, 1.0, "Adam learning rate of the critic", nullptr},
    {"dual_learning_rate", SettingType::Float, "1e-2", 0.0, 10.0, "Adam learning rate of the temperature and the Lagrange multipliers", nullptr},
    {"max_grad_norm", SettingType::Float, "40.0", 0.0, kNoMax, "global gradient-norm clip of policy and critic (0: off)", nullptr},
    {"target_period", SettingType::Int, "200", 1, kNoMax, "learner steps between copies online -> target (policy and critic)", nullptr},
    {"critic_torso", SettingType::IntList, "[256, 256]", 1, 65536, "hidden widths of the critic torso (first layer: layer norm + tanh)", nullptr},
    {"critic_head", SettingType::IntList, "[]", 1, 65536, "hidden widths of each per-task critic head", nullptr},
    {"critic_conv_channels", SettingType::IntList, "[128, 64, 64]", 1, 4096, "output channels of each conv layer of the critic's camera-image torso (HO2 paper, B.2)", nullptr},
    {"critic_conv_kernels", SettingType::IntList, "[4, 3, 3]", 1, 64, "square kernel size of each critic conv layer (HO2 paper, B.2)", nullptr},
    {"critic_conv_strides", SettingType::IntList, "[2, 2, 2]", 1, 64, "stride of each critic conv layer (HO2 paper, B.2)", nullptr},
    {"critic_target", SettingType::String, "\"td0\"", 0, 0, "critic regression target", "td0|nstep|retrace"},
    {"n_step", SettingType::Int, "5", 1, 10000, "horizon of the n-step target (critic_target = \"nstep\")", nullptr},
    {"retrace_lambda", SettingType::Float, "1.0", 0.0, 1.0, "trace decay lambda of Retrace (critic_target = \"retrace\")", nullptr},
    {"initial_temperature", SettingType::Float, "10.0", 1e-6, kNoMax, "initial temperature eta", nullptr},
    {"initial_dual_mean", SettingType::Float, "10.0", 1e-6, kNoMax, "initial multiplier of the mean trust region", nullptr},
    {"initial_dual_cov", SettingType::Float, "1000.0", 1e-6, kNoMax, "initial multiplier of the stddev trust region", nullptr},
    {"initial_dual_controller", SettingType::Float, "10.0", 1e-6, kNoMax, "initial multiplier of T_H", nullptr},
    {"initial_dual_termination", SettingType::Float, "10.0", 1e-6, kNoMax, "initial multiplier of T_T", nullptr},
    {"action_penalty", SettingType::Bool, "false", 0, 0, "add the MO-MPO action-bound penalty objective -||a - clip(a)||^2", nullptr},
    {"epsilon_penalty", SettingType::Float, "1e-3", 1e-9, 100.0, "KL bound of the action-penalty objective", nullptr},
};

enum class CriticTarget { Td0, NStep, Retrace };

// The settings read once into plain fields.
struct MpoConfig {
  double epsilon = 0.1;
  double epsilon_mu = 5e-4;
  double epsilon_sigma = 5e-5;
  double epsilon_alpha = 1e-4;
  double epsilon_t = 1e-4;
  int action_samples = 20;
  double gamma = 0.99;
  double reward_scale = 1.0;
  double policy_learning_rate = 3e-4;
  double critic_learning_rate = 3e-4;
  double dual_learning_rate = 1e-2;
  double max_grad_norm = 40.0;
  std::int64_t target_period = 200;
  std::vector<int> critic_torso{256, 256};
  std::vector<int> critic_head;
  ConvTorsoSpec critic_conv;
  CriticTarget critic_target = CriticTarget::Td0;
  int n_step = 5;
  double retrace_lambda = 1.0;
  double initial_temperature = 10.0;
  double initial_dual_mean = 10.0;
  double initial_dual_cov = 1000.0;
  double initial_dual_controller = 10.0;
  double initial_dual_termination = 10.0;
  bool action_penalty = false;
  double epsilon_penalty = 1e-3;
};

MpoConfig read_mpo_config(const Settings& settings);

}  // namespace ho2::mpo
