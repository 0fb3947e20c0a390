#pragma once
// The settings table of the mixture policy head (shared entries: ho2/options/network_settings.hpp).
#include "ho2/options/network_settings.hpp"

namespace ho2 {

inline constexpr SettingSpec kMixturePolicySettings[] = {
    policy_settings::kTorso,
    policy_settings::kHead,
    policy_settings::kConvChannels,
    policy_settings::kConvKernels,
    policy_settings::kConvStrides,
    policy_settings::kActivation,
    policy_settings::kLayerNormFirst,
    policy_settings::kNumOptions,
    policy_settings::kInitScale,
    policy_settings::kMinScale,
    policy_settings::kSpreadOptionMeans,
    policy_settings::kTanhMean,
    policy_settings::kMultiTaskHeads,
    policy_settings::kOptionGroups,
    policy_settings::kControllerGroups,
};

}  // namespace ho2
