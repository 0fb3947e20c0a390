// libFuzzer target: the plugin manifest checks, on manifests decoded from the
// input (the encoding is described at encode_manifest in harness.hpp).
#include <cstddef>
#include <cstdint>

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ho2_hardening::ManifestTarget target;
  ho2_hardening::require_message(target.run({reinterpret_cast<const char*>(data), size}));
  return 0;
}
