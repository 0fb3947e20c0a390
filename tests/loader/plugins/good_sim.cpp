// A valid plugin: simulator "tiny".
#include "ho2/register.hpp"
#include "tiny_simulator.hpp"

HO2_REGISTER_SIMULATOR(tiny, TinySimulator, "1.2.3", "a valid test simulator", kTinySettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, tiny))
