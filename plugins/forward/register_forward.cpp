// Plugin registration of the forward inference engine.
#include "forward_inference.hpp"
#include "ho2/register.hpp"

namespace {

constexpr ho2::SettingSpec kForwardSettings[] = {
    {"action_conditioning", ho2::SettingType::Bool, "true", 0.0, 0.0,
     "multiply in pi_L(a_{t-1} | s_{t-1}, o) of the replayed actions when propagating alpha (HO2 paper, A.4 ablates it)",
     nullptr},
};

}  // namespace

HO2_REGISTER_INFERENCE(forward, ho2::ForwardInference, "1.0.0",
                       "HO2 filtered option posterior by the exact forward recursion", kForwardSettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(inference, forward))
