// Plugin loading with Boost.DLL (header-only in Boost 1.74, std::filesystem paths).
#include "ho2/plugin_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>  // before boost/dll: boost/dll/library_info.hpp needs it

#include <boost/dll/shared_library.hpp>

#include "ho2/build_fingerprint.hpp"
#include "ho2/errors.hpp"
#include "ho2/inference_engine.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/plugin_api.hpp"
#include "ho2/plugin_manifest.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/simulator.hpp"
#include "ho2/text.hpp"
#include "ho2/version.hpp"

namespace ho2 {

namespace fs = std::filesystem;

struct PluginLibrary::Impl {
  boost::dll::shared_library library;
};

const char* type_name(SettingType type) {
  switch (type) {
    case SettingType::Bool: return "bool";
    case SettingType::Int: return "int";
    case SettingType::Float: return "float";
    case SettingType::String: return "string";
    case SettingType::IntList: return "int list";
    case SettingType::FloatList: return "float list";
    case SettingType::StringList: return "string list";
  }
  return "unknown";
}

SettingSchema make_schema(const SettingSpec* specs, std::uint32_t count) {
  SettingSchema schema;
  for (std::uint32_t i = 0; i < count; ++i) {
    const SettingSpec& s = specs[i];
    SettingInfo info;
    info.name = s.name ? s.name : "";
    info.type = s.type;
    info.required = s.default_toml == nullptr;
    info.default_toml = s.default_toml ? s.default_toml : "";
    info.min = s.min;
    info.max = s.max;
    info.meaning = s.meaning ? s.meaning : "";
    if (s.choices != nullptr && std::string_view(s.choices) == "@observation_groups") {
      info.refers_to = SettingRef::ObservationGroups;
    } else if (s.choices != nullptr && std::string_view(s.choices) == "@tasks") {
      info.refers_to = SettingRef::Tasks;
    } else if (s.choices != nullptr) {
      std::stringstream in(s.choices);
      for (std::string c; std::getline(in, c, '|');) info.choices.push_back(c);
    }
    schema.push_back(std::move(info));
  }
  return schema;
}

namespace {

// ELF magic and type ET_DYN: tells "not a shared library" apart from "a shared
// library the dynamic loader refused" (missing dependency, wrong architecture).
bool is_elf_shared_object(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char header[18] = {};
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return false;
  if (std::memcmp(header, "\x7f" "ELF", 4) != 0) return false;
  const bool little = header[5] == 1;
  const int type = little ? header[16] | (header[17] << 8) : (header[16] << 8) | header[17];
  return type == 3;  // ET_DYN
}

// The folder libho2.so was loaded from.
fs::path framework_library_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&framework_library_dir), &info) == 0 || info.dli_fname == nullptr) return {};
  std::error_code ec;
  return fs::weakly_canonical(fs::path(info.dli_fname), ec).parent_path();
}

// libho2.so's own fingerprint, from the macros this file is compiled with.
constexpr BuildFingerprint kFrameworkFingerprint = HO2_BUILD_FINGERPRINT;

std::string show_number(std::uint32_t v) { return v == kNotApplicable ? "n/a" : std::to_string(v); }
std::string show_bool(std::uint32_t v) { return v ? "true" : "false"; }

// The fingerprint's fields in the order they are compared and reported.
struct FingerprintField {
  const char* name;
  std::uint32_t (*get)(const BuildFingerprint&);
  std::string (*show)(std::uint32_t);
};
#define HO2_FIELD(name, member, show) \
  FingerprintField { name, [](const BuildFingerprint& f) { return static_cast<std::uint32_t>(f.member); }, show }
constexpr FingerprintField kFingerprintFields[] = {
    HO2_FIELD("compiler", compiler_family,
              [](std::uint32_t v) -> std::string {
                switch (static_cast<CompilerFamily>(v)) {
                  case CompilerFamily::Gcc: return "gcc";
                  case CompilerFamily::Clang: return "clang";
                  default: return "other (" + std::to_string(v) + ")";
                }
              }),
    HO2_FIELD("compiler major version", compiler_major, show_number),
    HO2_FIELD("C++ standard library", std_library,
              [](std::uint32_t v) -> std::string {
                switch (static_cast<StdLibrary>(v)) {
                  case StdLibrary::Libstdcxx: return "libstdc++";
                  case StdLibrary::Libcxx: return "libc++";
                  default: return "other (" + std::to_string(v) + ")";
                }
              }),
    HO2_FIELD("_GLIBCXX_USE_CXX11_ABI", glibcxx_use_cxx11_abi, show_number),
    HO2_FIELD("Eigen version", eigen_version,
              [](std::uint32_t v) {
                return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." + std::to_string(v % 100);
              }),
    HO2_FIELD("EIGEN_MAX_ALIGN_BYTES", eigen_max_align_bytes, show_number),
    HO2_FIELD("EIGEN_MAX_STATIC_ALIGN_BYTES", eigen_max_static_align_bytes, show_number),
    HO2_FIELD("EIGEN_MALLOC_ALREADY_ALIGNED", eigen_malloc_already_aligned, show_number),
    HO2_FIELD("sizeof(Eigen::Index)", eigen_index_size, show_number),
    HO2_FIELD("EIGEN_DEFAULT_TO_ROW_MAJOR", eigen_default_to_row_major,
              [](std::uint32_t v) -> std::string { return v ? "defined" : "undefined"; }),
    HO2_FIELD("sizeof(ho2::Matrix::Scalar)", scalar_size, show_number),
    HO2_FIELD("ho2::Matrix::Scalar is float", scalar_is_float, show_bool),
    HO2_FIELD("sizeof(std::string)", sizeof_string, show_number),
    HO2_FIELD("sizeof(std::vector<int>)", sizeof_vector, show_number),
};
#undef HO2_FIELD
static_assert(sizeof kFingerprintFields / sizeof(FingerprintField) * sizeof(std::uint32_t) == sizeof(BuildFingerprint),
              "every BuildFingerprint field is compared");

}  // namespace

const BuildFingerprint& framework_fingerprint() { return kFrameworkFingerprint; }

std::vector<std::string> fingerprint_mismatches(const BuildFingerprint& plugin, const BuildFingerprint& framework) {
  std::vector<std::string> out;
  for (const FingerprintField& f : kFingerprintFields)
    if (f.get(plugin) != f.get(framework))
      out.push_back(std::string(f.name) + " = " + f.show(f.get(plugin)) + ", this framework with " +
                    f.show(f.get(framework)));
  return out;
}

std::string describe(const BuildFingerprint& fingerprint) {
  std::string out;
  for (const FingerprintField& f : kFingerprintFields)
    out += (out.empty() ? "" : ", ") + std::string(f.name) + " = " + f.show(f.get(fingerprint));
  return out;
}

namespace {

bool is_known_kind(PluginKind kind) {
  return static_cast<std::uint32_t>(kind) <= static_cast<std::uint32_t>(PluginKind::Optimizer);
}
bool is_known_type(SettingType type) {
  return static_cast<std::uint32_t>(type) <= static_cast<std::uint32_t>(SettingType::StringList);
}
// ASCII only: the name becomes part of an exported symbol, whatever the locale.
bool is_identifier(const std::string& s) {
  const auto letter = [](char c) { return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  return !s.empty() && letter(s[0]) &&
         std::all_of(s.begin(), s.end(), [&](char c) { return letter(c) || (c >= '0' && c <= '9'); });
}

// The descriptor checks of read_manifest; every failure is NotAnHo2Plugin naming the file.
class ManifestChecker {
 public:
  explicit ManifestChecker(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw NotAnHo2Plugin(file_, "'" + file_ + "' has a corrupt manifest: " + what);
  }
  // A NUL-terminated text of at most `limit` characters (nullptr reads as empty).
  // strnlen stops at limit + 1, so a string without its NUL is not followed further.
  std::string text(const char* s, std::size_t limit, const std::string& what) const {
    if (s == nullptr) return {};
    const std::size_t length = strnlen(s, limit + 1);
    if (length > limit) fail(what + " is longer than " + std::to_string(limit) + " characters");
    return std::string(s, length);
  }

  PluginInfo plugin(const PluginDescriptor& d, std::uint32_t index) const {
    const std::string where = "plugin " + std::to_string(index);
    if (!is_known_kind(d.kind))
      fail(where + " has the unknown kind " + std::to_string(static_cast<std::uint32_t>(d.kind)));
    PluginInfo info;
    info.kind = d.kind;
    info.name = text(d.name, kMaxPluginNameLength, where + "'s name");
    if (!is_identifier(info.name)) fail(where + "'s name '" + info.name + "' is not a C identifier");
    const std::string plugin = std::string(kind_name(d.kind)) + " '" + info.name + "'";
    info.version = text(d.version, kMaxManifestTextLength, plugin + ": the version");
    info.description = text(d.description, kMaxManifestTextLength, plugin + ": the description");
    check_settings(d, plugin);
    info.settings = make_schema(d.settings, d.num_settings);
    return info;
  }

 private:
  void check_settings(const PluginDescriptor& d, const std::string& plugin) const {
    if (d.num_settings > kMaxSettingsPerPlugin)
      fail(plugin + " declares " + std::to_string(d.num_settings) + " settings (at most " +
           std::to_string(kMaxSettingsPerPlugin) + ")");
    if (d.num_settings > 0 && d.settings == nullptr)
      fail(plugin + " declares " + std::to_string(d.num_settings) + " settings but no settings table");
    for (std::uint32_t i = 0; i < d.num_settings; ++i) {
      const SettingSpec& s = d.settings[i];
      const std::string name = text(s.name, kMaxPluginNameLength, plugin + ": the name of setting " + std::to_string(i));
      if (name.empty()) fail(plugin + ": setting " + std::to_string(i) + " has no name");
      const std::string setting = plugin + ": setting '" + name + "'";
      if (!is_known_type(s.type))
        fail(setting + " has the unknown type " + std::to_string(static_cast<std::uint32_t>(s.type)));
      text(s.default_toml, kMaxManifestTextLength, setting + ": the default");
      text(s.meaning, kMaxManifestTextLength, setting + ": the meaning");
      text(s.choices, kMaxManifestTextLength, setting + ": the choices");
    }
  }

  std::string file_;
};

}  // namespace

ManifestContents read_manifest(const PluginManifest& manifest, const fs::path& path) {
  const std::string file = path.string();
  if (manifest.magic != kManifestMagic)
    throw NotAnHo2Plugin(file, "'" + file + "' exports " + kManifestSymbol + " but its magic number is wrong");
  if (manifest.abi_version != kAbiVersion) {
    // Only the version string is read from a manifest of another ABI: its third
    // field in every layout so far; shown cut short rather than followed far.
    const char* version = manifest.framework_version;
    const std::string shown = version ? std::string(version, strnlen(version, 64)) : "";
    throw AbiMismatch(file, "'" + file + "' was built for ho2 plugin ABI " + std::to_string(manifest.abi_version) +
                                " (framework " + shown + "); this framework (" + HO2_VERSION_STRING + ") has ABI " +
                                std::to_string(kAbiVersion) + ": rebuild the plugin");
  }
  // Same ABI version, so the manifest has the fingerprint.
  if (const auto diff = fingerprint_mismatches(manifest.build, kFrameworkFingerprint); !diff.empty()) {
    std::string fields;
    for (const auto& d : diff) fields += (fields.empty() ? "" : "; ") + d;
    throw AbiMismatch(file, "plugin '" + file + "' was built with " + fields +
                                ": rebuild the plugin with the framework's compile flags "
                                "(find_package(ho2) and ho2_add_plugin apply them)");
  }
  const ManifestChecker check(file);
  ManifestContents out;
  out.framework_version = check.text(manifest.framework_version, kMaxManifestTextLength, "the framework version");
  out.fingerprint = manifest.build;
  if (manifest.num_plugins > kMaxPluginsPerLibrary)
    check.fail("it declares " + std::to_string(manifest.num_plugins) + " plugins (at most " +
               std::to_string(kMaxPluginsPerLibrary) + ")");
  if (manifest.num_plugins > 0 && manifest.plugins == nullptr)
    check.fail("it declares " + std::to_string(manifest.num_plugins) + " plugins but no descriptors");
  for (std::uint32_t i = 0; i < manifest.num_plugins; ++i) {
    PluginInfo info = check.plugin(manifest.plugins[i], i);
    info.file = path;
    for (const PluginInfo& earlier : out.plugins)
      if (earlier.kind == info.kind && earlier.name == info.name)
        check.fail(std::string(kind_name(info.kind)) + " '" + info.name + "' is declared twice");
    out.plugins.push_back(std::move(info));
  }
  return out;
}

PluginLibrary::PluginLibrary(fs::path file) : file_(std::move(file)), impl_(std::make_shared<Impl>()) {}

std::shared_ptr<PluginLibrary> PluginLibrary::open(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec) || fs::is_directory(path, ec))
    throw PluginFileMissing(path.string(), "plugin file '" + path.string() + "' does not exist");
  const fs::path file = fs::absolute(path);
  if (!is_elf_shared_object(file))
    throw NotASharedLibrary(file.string(), "'" + file.string() + "' is not a shared library (no ELF shared-object header)");

  std::shared_ptr<PluginLibrary> lib(new PluginLibrary(file));
  try {
    // rtld_now: unresolved symbols fail here, as a typed error, not mid-run.
    lib->impl_->library.load(file, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    throw NotASharedLibrary(file.string(), "'" + file.string() + "' could not be loaded as a shared library: " + e.what());
  }
  if (!lib->impl_->library.has(kManifestSymbol))
    throw NotAnHo2Plugin(file.string(), "'" + file.string() + "' is a shared library but not an ho2 plugin (it exports no " +
                                            kManifestSymbol + ")");
  // The manifest is constant-initialised plain data: reading it runs no plugin code.
  ManifestContents manifest =
      read_manifest(lib->impl_->library.get_alias<const PluginManifest>(kManifestSymbol), file);
  for (const PluginInfo& info : manifest.plugins) {
    const std::string symbol = factory_symbol(info.kind, info.name);
    if (!lib->impl_->library.has(symbol))
      throw NotAnHo2Plugin(file.string(), "'" + file.string() + "' declares " + kind_name(info.kind) + " '" + info.name +
                                              "' but exports no factory " + symbol);
  }
  lib->framework_version_ = std::move(manifest.framework_version);
  lib->fingerprint_ = manifest.fingerprint;
  lib->plugins_ = std::move(manifest.plugins);
  return lib;
}

const PluginInfo* PluginLibrary::find(PluginKind kind, const std::string& name) const {
  for (const auto& p : plugins_)
    if (p.kind == kind && p.name == name) return &p;
  return nullptr;
}

template <class T, class... Args>
PluginPtr<T> PluginLibrary::create(const std::string& name, const Args&... args) const {
  constexpr PluginKind kind = PluginTraits<T>::kind;
  if (find(kind, name) == nullptr)
    throw UnknownPlugin(std::string("'") + file_.string() + "' has no " + kind_name(kind) + " plugin '" + name + "'");
  auto& factory = impl_->library.get_alias<typename PluginTraits<T>::Factory>(factory_symbol(kind, name));
  T* object = nullptr;
  try {
    object = factory(args...);
  } catch (const std::exception& e) {
    throw FactoryError(file_.string(), std::string(kind_name(kind)) + " plugin '" + name + "' (" + file_.string() +
                                           ") failed to start: " + e.what());
  } catch (...) {
    throw FactoryError(file_.string(), std::string(kind_name(kind)) + " plugin '" + name + "' (" + file_.string() +
                                           ") failed to start with a non-standard exception");
  }
  if (object == nullptr)
    throw FactoryError(file_.string(), std::string(kind_name(kind)) + " plugin '" + name + "' returned no object");
  return PluginPtr<T>(object, PluginDeleter{impl_});
}

PluginPtr<Simulator> PluginLibrary::create_simulator(const std::string& name, const Settings& settings) const {
  return create<Simulator>(name, settings);
}
PluginPtr<PolicyHead> PluginLibrary::create_policy(const std::string& name, const Settings& settings,
                                                   const EnvSpec& env, std::uint64_t seed) const {
  return create<PolicyHead>(name, settings, env, seed);
}
PluginPtr<InferenceEngine> PluginLibrary::create_inference(const std::string& name, const Settings& settings) const {
  return create<InferenceEngine>(name, settings);
}
PluginPtr<Optimizer> PluginLibrary::create_optimizer(const std::string& name, const Settings& settings,
                                                     const OptimizerContext& context) const {
  return create<Optimizer>(name, settings, context);
}

// ---------------------------------------------------------------- registry

std::vector<fs::path> PluginRegistry::search_path(const std::vector<fs::path>& config_paths) {
  std::vector<fs::path> out(config_paths.begin(), config_paths.end());
  if (const char* env = std::getenv("HO2_PLUGIN_PATH")) {
    std::stringstream in(env);
    for (std::string entry; std::getline(in, entry, ':');)
      if (!entry.empty()) out.emplace_back(entry);
  }
  // The plugins that belong with this libho2.so: the build's folder when it runs
  // from the build tree, else <its lib folder>/ho2/plugins (so an installation is
  // relocatable and never picks up a build tree's plugins).
  std::error_code ec;
  const fs::path dir = framework_library_dir() == fs::weakly_canonical(HO2_BUILD_LIB_DIR, ec)
                           ? fs::path(HO2_BUILD_PLUGIN_DIR)
                           : framework_library_dir() / "ho2" / "plugins";
  if (fs::is_directory(dir, ec)) out.push_back(dir);
  return out;
}

PluginRegistry::PluginRegistry(const std::vector<fs::path>& search_path) {
  std::vector<fs::path> seen;
  for (const auto& entry : search_path) {
    std::error_code ec;
    std::vector<fs::path> files;
    if (fs::is_directory(entry, ec)) {
      for (const auto& f : fs::directory_iterator(entry, ec)) {
        const std::string n = f.path().filename().string();
        if (n.rfind("libho2_", 0) == 0 && f.path().extension() == ".so") files.push_back(f.path());
      }
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(entry);  // a file entry, or a missing one: open() reports it
    }
    for (const auto& f : files) {
      const fs::path canonical = fs::weakly_canonical(f, ec);
      // The same folder reached twice (config path and build folder) is not a duplicate.
      if (std::find(seen.begin(), seen.end(), canonical) != seen.end()) continue;
      seen.push_back(canonical);
      add(PluginLibrary::open(f));
    }
  }
}

void PluginRegistry::add(std::shared_ptr<PluginLibrary> library) {
  for (const auto& p : library->plugins())
    for (const auto& other : libraries_)
      if (const PluginInfo* q = other->find(p.kind, p.name))
        throw DuplicatePlugin(library->file().string(),
                              std::string("two plugins register ") + kind_name(p.kind) + " '" + p.name +
                                  "': " + q->file.string() + " and " + p.file.string());
  libraries_.push_back(std::move(library));
}

std::vector<const PluginInfo*> PluginRegistry::plugins() const {
  std::vector<const PluginInfo*> out;
  for (const auto& lib : libraries_)
    for (const auto& p : lib->plugins()) out.push_back(&p);
  return out;
}

std::vector<const PluginInfo*> PluginRegistry::plugins(PluginKind kind) const {
  std::vector<const PluginInfo*> out;
  for (const PluginInfo* p : plugins())
    if (p->kind == kind) out.push_back(p);
  return out;
}

const PluginLibrary& PluginRegistry::library(PluginKind kind, const std::string& name) const {
  for (const auto& lib : libraries_)
    if (lib->find(kind, name)) return *lib;
  std::vector<std::string> names;
  for (const PluginInfo* p : plugins(kind)) names.push_back(p->name);
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  throw UnknownPlugin(std::string("no ") + kind_name(kind) + " plugin named '" + name + "'" + did_you_mean(name, names) +
                      "; known: " + (known.empty() ? "none" : known));
}

const PluginInfo& PluginRegistry::info(PluginKind kind, const std::string& name) const {
  return *library(kind, name).find(kind, name);
}

}  // namespace ho2
