#pragma once
// The checks on a plugin library's manifest, apart from loading the library: a pure
// function of the plain data, so tests and fuzz targets can run it on manifests
// built in memory (tests/hardening/). PluginLibrary::open calls it on the manifest a
// library exports, then checks that every declared factory is exported.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ho2/abi.hpp"
#include "ho2/plugin_loader.hpp"

namespace ho2 {

// Bounds no real manifest comes near. A corrupt count or a string without its NUL
// fails at the bound instead of being followed through the library's memory.
inline constexpr std::uint32_t kMaxPluginsPerLibrary = 256;
inline constexpr std::uint32_t kMaxSettingsPerPlugin = 1024;
inline constexpr std::size_t kMaxPluginNameLength = 128;     // part of the factory symbol
inline constexpr std::size_t kMaxManifestTextLength = 1 << 16;  // versions, descriptions, settings' texts

// What a valid manifest declares, copied out of the library's memory.
struct ManifestContents {
  std::string framework_version;
  BuildFingerprint fingerprint{};
  std::vector<PluginInfo> plugins;  // each with `file` set
};

// Checks, in this order: the magic (NotAnHo2Plugin); the ABI version (AbiMismatch,
// naming both versions; nothing past the version is read from a manifest of another
// ABI); the build fingerprint (AbiMismatch naming every differing field); the plugin
// count and every descriptor: a known kind, a name that is a C identifier, bounded
// texts, a bounded settings table with known types, no kind and name twice
// (NotAnHo2Plugin). Every message names `file`.
ManifestContents read_manifest(const PluginManifest& manifest, const std::filesystem::path& file);

}  // namespace ho2
