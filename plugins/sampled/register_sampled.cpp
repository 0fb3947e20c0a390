// Plugin registration of the sampled-options inference engine.
#include "ho2/register.hpp"
#include "sampled_inference.hpp"

namespace {

constexpr ho2::SettingSpec kSampledSettings[] = {
    {"source", ho2::SettingType::String, "\"executed\"", 0.0, 0.0,
     "where the propagated option samples come from: the buffer's executed options or a chain drawn while learning "
     "(HO2 paper, A.6)",
     "executed|fresh"},
};

}  // namespace

HO2_REGISTER_INFERENCE(sampled, ho2::SampledInference, "1.0.0",
                       "Option samples instead of the posterior along the segment (HO2 paper, A.6 ablation)",
                       kSampledSettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(inference, sampled))
