// Declares a plugin in its manifest but exports no factory for it.
#include <boost/dll/alias.hpp>

#include "ho2/abi.hpp"
#include "ho2/build_fingerprint.hpp"
#include "ho2/version.hpp"

namespace {
constexpr ho2::PluginDescriptor kEntries[] = {
    {ho2::PluginKind::Simulator, "ghost", "1.0.0", "has no factory", nullptr, 0}};
constexpr ho2::PluginManifest kManifest = {ho2::kManifestMagic, ho2::kAbiVersion, HO2_VERSION_STRING, kEntries, 1,
                                           HO2_BUILD_FINGERPRINT};
}  // namespace
BOOST_DLL_ALIAS(kManifest, ho2_plugin_manifest)
