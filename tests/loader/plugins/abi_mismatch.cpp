// A manifest claiming another ABI version: the loader must refuse it before
// touching the factory.
#include <boost/dll/alias.hpp>

#include "ho2/abi.hpp"

namespace {
constexpr ho2::PluginDescriptor kEntries[] = {
    {ho2::PluginKind::Simulator, "future", "1.0.0", "built for a future ABI", nullptr, 0}};
constexpr ho2::PluginManifest kManifest = {ho2::kManifestMagic, ho2::kAbiVersion + 41, "9.0.0", kEntries, 1, {}};
}  // namespace
BOOST_DLL_ALIAS(kManifest, ho2_plugin_manifest)
