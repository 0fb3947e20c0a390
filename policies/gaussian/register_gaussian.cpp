// Plugin registration of the gaussian policy head.
#include "gaussian_policy.hpp"
#include "gaussian_settings.hpp"
#include "ho2/register.hpp"

HO2_REGISTER_POLICY(gaussian, ho2::GaussianPolicy, "1.0.0",
                    "Flat MPO policy: one Gaussian with state-dependent mean and scale", ho2::kGaussianPolicySettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(policy, gaussian))
