// Registration of the `mpo` optimizer plugin.
#include "ho2/register.hpp"
#include "mpo_optimizer.hpp"
#include "mpo_settings.hpp"

HO2_REGISTER_OPTIMIZER(mpo, ho2::MpoOptimizer, "1.0.0",
                       "MPO with decoupled trust regions for flat, mixture (RHPO) and option (HO2) policies",
                       ho2::mpo::kMpoSettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(optimizer, mpo))
