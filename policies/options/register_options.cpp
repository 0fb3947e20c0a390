// Plugin registration of the options policy head.
#include "ho2/register.hpp"
#include "options_policy.hpp"
#include "options_settings.hpp"

HO2_REGISTER_POLICY(options, ho2::OptionPolicy, "1.0.0",
                    "HO2 option policy: K Gaussian options, controller pi_C and terminations beta",
                    ho2::kOptionPolicySettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(policy, options))
