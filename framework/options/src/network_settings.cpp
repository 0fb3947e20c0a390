// Resolves the shared policy settings (see network_settings.hpp).
#include "ho2/options/network_settings.hpp"

#include <stdexcept>

namespace ho2::policy_settings {

Activation parse_activation(const std::string& name) {
  if (name == "elu") return Activation::Elu;
  if (name == "relu") return Activation::Relu;
  if (name == "tanh") return Activation::Tanh;
  throw std::invalid_argument("policy: activation must be elu, relu or tanh, got '" + name + "'");
}

namespace {
std::vector<int> int_list(const Settings& s, const char* key) {
  std::vector<int> out;
  for (std::int64_t v : s.get_int_list(key)) out.push_back(static_cast<int>(v));
  return out;
}
}  // namespace

OptionNetworkConfig network_config(const Settings& s, bool controller, bool terminations) {
  OptionNetworkConfig c;
  c.torso = int_list(s, kTorso.name);
  c.head = int_list(s, kHead.name);
  if (s.has(kConvChannels.name)) c.conv.channels = int_list(s, kConvChannels.name);
  if (s.has(kConvKernels.name)) c.conv.kernels = int_list(s, kConvKernels.name);
  if (s.has(kConvStrides.name)) c.conv.strides = int_list(s, kConvStrides.name);
  c.activation = parse_activation(s.get_string(kActivation.name));
  c.layer_norm_first = s.get_bool(kLayerNormFirst.name);
  c.num_options = s.has(kNumOptions.name) ? static_cast<int>(s.get_int(kNumOptions.name)) : 1;
  c.controller = controller;
  c.terminations = terminations;
  c.init_scale = s.get_float(kInitScale.name);
  c.min_scale = s.get_float(kMinScale.name);
  c.spread_option_means = s.get_bool(kSpreadOptionMeans.name);
  c.tanh_mean = s.get_bool(kTanhMean.name);
  c.multi_task_heads = s.has(kMultiTaskHeads.name) && s.get_bool(kMultiTaskHeads.name);
  c.option_groups = s.get_string_list(kOptionGroups.name);
  if (s.has(kControllerGroups.name)) c.controller_groups = s.get_string_list(kControllerGroups.name);
  if (s.has(kTerminationGroups.name)) c.termination_groups = s.get_string_list(kTerminationGroups.name);
  return c;
}

}  // namespace ho2::policy_settings
