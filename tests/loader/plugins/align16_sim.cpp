// The valid simulator of good_sim, but compiled with EIGEN_MAX_ALIGN_BYTES=16
// (CMakeLists.txt) while the framework has its default (32 with AVX, 64 with
// AVX-512): the loader must refuse it naming the field and both values.
#include "ho2/register.hpp"
#include "tiny_simulator.hpp"

static_assert(EIGEN_MAX_ALIGN_BYTES == 16);

HO2_REGISTER_SIMULATOR(tiny_align16, TinySimulator, "1.2.3", "built with another Eigen alignment", kTinySettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, tiny_align16))
