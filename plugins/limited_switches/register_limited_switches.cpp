// Plugin registration of the limited-switches inference engine.
#include "ho2/register.hpp"
#include "limited_switches_inference.hpp"

namespace {

constexpr ho2::SettingSpec kLimitedSwitchesSettings[] = {
    {"max_switches", ho2::SettingType::Int, "2", 0.0, 1e6,
     "most terminations (switches) per replayed segment and per acting window (HO2 paper, B.1: 2 per 8 steps)", nullptr},
    {"window", ho2::SettingType::Int, "8", 1.0, 1e6,
     "acting: steps after which the switch count restarts; match the segment length (HO2 paper, Table 3: 8)", nullptr},
    {"action_conditioning", ho2::SettingType::Bool, "true", 0.0, 0.0,
     "multiply in pi_L(a_{t-1} | s_{t-1}, o) of the replayed actions when propagating alpha (HO2 paper, A.4 ablates it)",
     nullptr},
};

}  // namespace

HO2_REGISTER_INFERENCE(limited_switches, ho2::LimitedSwitchesInference, "1.0.0",
                       "HO2 option posterior with a limited number of switches per segment (HO2 paper, Eq. 17)",
                       kLimitedSwitchesSettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(inference, limited_switches))
