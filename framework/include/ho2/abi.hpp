#pragma once
// The plugin ABI: plain data a plugin library exports next to its factories.
//
// The loader reads `PluginManifest` (through the Boost.DLL alias
// `ho2_plugin_manifest`) and checks its magic, ABI version and build fingerprint
// before it calls a single function of the plugin. Everything here is plain data (no virtuals, no
// std:: types) so that reading it is safe even when the plugin was built against
// another framework version.
#include <cstdint>

namespace ho2 {

// Bump whenever an interface header, Settings, a factory signature or the manifest
// layout changes.
// 4: Optimizer::metric_info
// 5: build fingerprint in the manifest
// 6: the tape's extension types public (TapeNode, BackwardFn); option machinery,
//    task logic and conformance suites in libraries of their own
// 7: Simulator::cameras and Simulator::render
// 8: EnvSpec::images and Simulator::observe_images (camera observations)
inline constexpr std::uint32_t kAbiVersion = 8;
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
// each element), or nullptr; "@observation_groups" or "@tasks" instead: each string
// names an observation group or a task of the experiment's simulator, checked once
// the simulator is built.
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
  const char* name;         // C identifier, unique per kind among the loaded plugins
  const char* version;      // the plugin's own version, e.g. "1.0.0"
  const char* description;  // one line
  const SettingSpec* settings;
  std::uint32_t num_settings;
};

// What the binary layout of the framework's public types depends on besides the
// headers themselves (which kAbiVersion covers): compiler, standard library and
// Eigen configuration of the translation unit that exported the manifest. Filled in
// by HO2_BUILD_FINGERPRINT (ho2/build_fingerprint.hpp) with the including TU's
// macros; the loader compares it field by field with libho2.so's own.
enum class CompilerFamily : std::uint32_t { Other = 0, Gcc = 1, Clang = 2 };
enum class StdLibrary : std::uint32_t { Other = 0, Libstdcxx = 1, Libcxx = 2 };
inline constexpr std::uint32_t kNotApplicable = 0xFFFFFFFFu;  // e.g. the dual ABI flag without libstdc++

struct BuildFingerprint {
  CompilerFamily compiler_family;
  std::uint32_t compiler_major;
  StdLibrary std_library;
  std::uint32_t glibcxx_use_cxx11_abi;         // _GLIBCXX_USE_CXX11_ABI, or kNotApplicable
  std::uint32_t eigen_version;                 // world * 10000 + major * 100 + minor
  std::uint32_t eigen_max_align_bytes;         // EIGEN_MAX_ALIGN_BYTES
  std::uint32_t eigen_max_static_align_bytes;  // EIGEN_MAX_STATIC_ALIGN_BYTES
  std::uint32_t eigen_malloc_already_aligned;  // EIGEN_MALLOC_ALREADY_ALIGNED (how aligned_free frees)
  std::uint32_t eigen_index_size;              // sizeof(Eigen::Index)
  std::uint32_t eigen_default_to_row_major;    // EIGEN_DEFAULT_TO_ROW_MAJOR defined
  std::uint32_t scalar_size;                   // sizeof(ho2::Matrix::Scalar)
  std::uint32_t scalar_is_float;               // ho2::Matrix::Scalar is float
  std::uint32_t sizeof_string;                 // sizeof(std::string): catch-all for the std:: layouts
  std::uint32_t sizeof_vector;                 // sizeof(std::vector<int>) (_GLIBCXX_DEBUG changes it)
};

// magic and abi_version come first and never move: a manifest of any ABI version is
// identified and refused by its version before the loader reads anything else.
struct PluginManifest {
  std::uint32_t magic;        // kManifestMagic
  std::uint32_t abi_version;  // kAbiVersion of the framework the plugin was built with
  const char* framework_version;
  const PluginDescriptor* plugins;
  std::uint32_t num_plugins;
  BuildFingerprint build;  // since ABI 5
};

}  // namespace ho2
