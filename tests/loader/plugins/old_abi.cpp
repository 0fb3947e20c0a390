// A plugin from before the build fingerprint (ABI 4): its manifest ends after
// num_plugins. The loader must refuse it by its ABI version without reading further.
#include <boost/dll/alias.hpp>
#include <cstdint>

#include "ho2/abi.hpp"

namespace {
struct ManifestV4 {
  std::uint32_t magic;
  std::uint32_t abi_version;
  const char* framework_version;
  const ho2::PluginDescriptor* plugins;
  std::uint32_t num_plugins;
};
constexpr ho2::PluginDescriptor kEntries[] = {
    {ho2::PluginKind::Simulator, "old", "1.0.0", "built for ABI 4", nullptr, 0}};
constexpr ManifestV4 kManifest = {ho2::kManifestMagic, 4, "0.1.0", kEntries, 1};
}  // namespace
BOOST_DLL_ALIAS(kManifest, ho2_plugin_manifest)
