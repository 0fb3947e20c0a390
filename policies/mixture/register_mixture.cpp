// Plugin registration of the mixture policy head.
#include "ho2/register.hpp"
#include "mixture_policy.hpp"
#include "mixture_settings.hpp"

HO2_REGISTER_POLICY(mixture, ho2::MixturePolicy, "1.0.0",
                    "RHPO mixture policy: K Gaussian components and a categorical controller",
                    ho2::kMixturePolicySettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(policy, mixture))
