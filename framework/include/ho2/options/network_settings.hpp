#pragma once
// The settings the three policy heads share, as constexpr SettingSpec entries each
// head lists in its own table (names are shared so configs read the same across
// heads), and the OptionNetworkConfig they resolve to. Defaults: HO2 paper, Tables 3-4.
#include "ho2/abi.hpp"
#include "ho2/options/option_network.hpp"
#include "ho2/settings.hpp"

namespace ho2::policy_settings {

inline constexpr SettingSpec kTorso = {"torso",      SettingType::IntList,
                                       "[256, 256]", 1.0,
                                       65536.0,      "hidden layer widths of the torso (HO2 paper, Table 3: 256-256)",
                                       nullptr};
inline constexpr SettingSpec kConvChannels = {
    "conv_channels", SettingType::IntList, "[128, 64, 64]", 1.0, 4096.0,
    "output channels of each conv layer of a part that sees camera images (HO2 paper, B.2: 128, 64, 64)", nullptr};
inline constexpr SettingSpec kConvKernels = {"conv_kernels",
                                             SettingType::IntList,
                                             "[4, 3, 3]",
                                             1.0,
                                             64.0,
                                             "square kernel size of each conv layer (HO2 paper, B.2: 4, 3, 3)",
                                             nullptr};
inline constexpr SettingSpec kConvStrides = {
    "conv_strides", SettingType::IntList, "[2, 2, 2]", 1.0, 64.0, "stride of each conv layer (HO2 paper, B.2: 2)",
    nullptr};
inline constexpr SettingSpec kHead = {"head",  SettingType::IntList,
                                      "[]",    1.0,
                                      65536.0, "hidden layer widths of each part after the torso (HO2 paper, Table 4: [100])",
                                      nullptr};
inline constexpr SettingSpec kActivation = {
    "activation",   SettingType::String, "\"elu\"", 0.0, 0.0, "activation of the hidden layers (HO2 paper, Table 3: elu)",
    "elu|relu|tanh"};
inline constexpr SettingSpec kLayerNormFirst = {"layer_norm_first",
                                                SettingType::Bool,
                                                "true",
                                                0.0,
                                                0.0,
                                                "layer norm followed by tanh on the first torso layer (HO2 paper, Table 3)",
                                                nullptr};
inline constexpr SettingSpec kNumOptions = {
    "num_options", SettingType::Int, "4", 1.0, 256.0, "number of options / mixture components K (HO2 paper, Table 3: 4)",
    nullptr};
inline constexpr SettingSpec kInitScale = {
    "init_scale", SettingType::Float, "0.3", 1e-6, 1e3, "action stddev of every option at initialisation", nullptr};
inline constexpr SettingSpec kMinScale = {
    "min_scale", SettingType::Float, "1e-4", 1e-9, 1e3, "floor added to the softplus stddev", nullptr};
inline constexpr SettingSpec kSpreadOptionMeans = {
    "spread_option_means",
    SettingType::Bool,
    "true",
    0.0,
    0.0,
    "start the K option means spread between action minimum and maximum (HO2 paper, B.1)",
    nullptr};
inline constexpr SettingSpec kTanhMean = {
    "tanh_mean",
    SettingType::Bool,
    "true",
    0.0,
    0.0,
    "squash every option mean into the action bounds, mid + half * tanh(x) (no effect without bounds)",
    nullptr};
inline constexpr SettingSpec kMultiTaskHeads = {
    "multi_task_heads",
    SettingType::Bool,
    "false",
    0.0,
    0.0,
    "one controller / termination head per task, selected by the row's task index (HO2 paper, Table 4, A.3)",
    nullptr};
inline constexpr SettingSpec kOptionGroups = {"option_groups",
                                              SettingType::StringList,
                                              "[]",
                                              0.0,
                                              0.0,
                                              "observation groups the options see (information asymmetry); empty = all",
                                              "@observation_groups"};
inline constexpr SettingSpec kControllerGroups = {"controller_groups",
                                                  SettingType::StringList,
                                                  "[]",
                                                  0.0,
                                                  0.0,
                                                  "observation groups the controller sees; empty = all",
                                                  "@observation_groups"};
inline constexpr SettingSpec kTerminationGroups = {"termination_groups",
                                                   SettingType::StringList,
                                                   "[]",
                                                   0.0,
                                                   0.0,
                                                   "observation groups the terminations see; empty = all",
                                                   "@observation_groups"};

// The network configuration from a head's resolved settings. Keys a head did not
// declare keep their defaults (the gaussian head has no num_options: K = 1; no
// controller or termination groups). `controller` / `terminations` say which parts
// the head has.
OptionNetworkConfig network_config(const Settings& settings, bool controller, bool terminations);

// "elu" | "relu" | "tanh"; throws std::invalid_argument otherwise.
Activation parse_activation(const std::string& name);

}  // namespace ho2::policy_settings
