// Registers the same kind and name as good_sim: loading both is DuplicatePlugin.
#include "ho2/register.hpp"
#include "tiny_simulator.hpp"

HO2_REGISTER_SIMULATOR(tiny, TinySimulator, "9.9.9", "a second simulator named tiny", kTinySettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, tiny))
