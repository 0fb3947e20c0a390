#pragma once
// The plugin ABI: plain data a plugin library exports next to its factories.
//
// The loader reads `PluginManifest` (through the Boost.DLL alias
// `ho2_plugin_manifest`) and checks its magic and ABI version before it calls a
// single function of the plugin. Everything here is plain data (no virtuals, no
// std:: types) so that reading it is safe even when the plugin was built against
// another framework version.
#include <cstdint>

namespace ho2 {

// Bump whenever an interface header, Settings or a factory signature changes.
inline constexpr std::uint32_t kAbiVersion = 3;  // 3: Parameter::trainable
inline constexpr std::uint32_t kManifestMagic = 0x484F3250u;  // "HO2P"

enum class PluginKind : std::uint32_t { Simulator = 0, PolicyHead = 1, InferenceEngine = 2, Optimizer = 3 };

// Name used in config sections, factory symbols and messages.
constexpr const char* kind_name(PluginKind k) {
  switch (k) {
    case PluginKind::Simulator: return "simulator";
    case PluginKind::PolicyHead: return "policy";
    case PluginKind::InferenceEngine: return "inference";
    case PluginKind::Optimizer: return "optimizer";
  }
  return "unknown";
}

enum class SettingType : std::uint32_t { Bool, Int, Float, String, IntList, FloatList, StringList };

// One declared setting. `default_toml` is a TOML value literal ("256", "[256, 256]",
// "\"elu\"", "true"); nullptr marks a required setting. `min`/`max` bound numbers
// (and every element of numeric lists), inclusive; min >= max means unbounded.
// `choices` is a '|'-separated list of the allowed strings (for string lists: of
// each element), or nullptr.
struct SettingSpec {
  const char* name;
  SettingType type;
  const char* default_toml;
  double min;
  double max;
  const char* meaning;
  const char* choices;
};

struct PluginDescriptor {
  PluginKind kind;
  const char* name;         // equals the plugin's folder name
  const char* version;      // the plugin's own version, e.g. "1.0.0"
  const char* description;  // one line
  const SettingSpec* settings;
  std::uint32_t num_settings;
};

struct PluginManifest {
  std::uint32_t magic;        // kManifestMagic
  std::uint32_t abi_version;  // kAbiVersion of the framework the plugin was built with
  const char* framework_version;
  const PluginDescriptor* plugins;
  std::uint32_t num_plugins;
};

}  // namespace ho2
