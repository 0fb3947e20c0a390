// libFuzzer target: the experiment-file loader. An input is TOML text, optionally
// followed by a line "--set" and one override per line (split_config_input).
#include <cstddef>
#include <cstdint>

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ho2_hardening::ConfigTarget target(std::filesystem::path(HO2_SOURCE_DIR) / "configs" / "hostile.toml");
  const auto input = ho2_hardening::split_config_input({reinterpret_cast<const char*>(data), size});
  ho2_hardening::require_message(target.run(input));
  return 0;
}
