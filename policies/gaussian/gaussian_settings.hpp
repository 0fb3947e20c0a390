#pragma once
// The settings table of the gaussian policy head (shared entries: ho2/options/network_settings.hpp).
#include "ho2/options/network_settings.hpp"

namespace ho2 {

inline constexpr SettingSpec kGaussianPolicySettings[] = {
    policy_settings::kTorso,
    policy_settings::kHead,
    policy_settings::kConvChannels,
    policy_settings::kConvKernels,
    policy_settings::kConvStrides,
    policy_settings::kActivation,
    policy_settings::kLayerNormFirst,
    policy_settings::kInitScale,
    policy_settings::kMinScale,
    policy_settings::kSpreadOptionMeans,
    policy_settings::kTanhMean,
    policy_settings::kOptionGroups,
};

}  // namespace ho2
