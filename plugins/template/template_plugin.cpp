// Registers the four template plugins of the library `libho2_template.so`. Only
// constant-initialised tables live here: the loader reads the manifest before any
// plugin code runs, so no dynamically-initialised global may exist in a plugin.
#include "ho2/register.hpp"
#include "template_inference.hpp"
#include "template_optimizer.hpp"
#include "template_policy.hpp"
#include "template_simulator.hpp"

HO2_REGISTER_SIMULATOR(template_simulator, ho2::TemplateSimulator, "1.0.0",
                       "Template: a 1-D point that must reach the origin", ho2::kTemplateSimulatorSettings)
HO2_REGISTER_POLICY(template_policy, ho2::TemplatePolicy, "1.0.0",
                    "Template: linear Gaussian policy (K = 1), one mean head per task", ho2::kTemplatePolicySettings)
HO2_REGISTER_INFERENCE(template_inference, ho2::TemplateInference, "1.0.0",
                       "Template: prior-only posterior alpha_t = pi_C(s_t) (the mixture case)",
                       ho2::kTemplateInferenceSettings)
HO2_REGISTER_OPTIMIZER(template_optimizer, ho2::TemplateOptimizer, "1.0.0",
                       "Template: critic-free reward-weighted maximum likelihood with Adam",
                       ho2::kTemplateOptimizerSettings)

// One manifest per library, listing every plugin it registers.
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, template_simulator), HO2_DESCRIPTOR(policy, template_policy),
                    HO2_DESCRIPTOR(inference, template_inference), HO2_DESCRIPTOR(optimizer, template_optimizer))
