// libFuzzer target: the checkpoint reader and everything a resume restores from a
// checkpoint. An input that starts with the checkpoint magic is a whole file (as
// the mutation test saves its failures); any other input is a payload, framed with
// header and checksum first, since a fuzzer does not find its way past a checksum.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ho2_hardening::CheckpointTarget target(std::filesystem::path(HO2_SOURCE_DIR) / "configs" / "pointmass.toml",
                                                std::filesystem::temp_directory_path() / "ho2_fuzz_checkpoint");
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const bool whole_file = bytes.substr(0, 8) == std::string_view("HO2CKPT\0", 8);
  ho2_hardening::require_message(whole_file ? target.run_file(bytes) : target.run_payload(bytes));
  return 0;
}
