// A plugin whose constructor throws: creating it is FactoryError.
#include <stdexcept>

#include "ho2/register.hpp"
#include "tiny_simulator.hpp"

class ThrowingSimulator : public TinySimulator {
 public:
  explicit ThrowingSimulator(const ho2::Settings& s) : TinySimulator(s) {
    throw std::runtime_error("model file sphere.xml not found");
  }
};

HO2_REGISTER_SIMULATOR(throwing, ThrowingSimulator, "1.0.0", "always fails to start", kTinySettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, throwing))
