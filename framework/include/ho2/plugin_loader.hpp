#pragma once
// Loading plugin libraries and creating objects from them.
//
// PluginLibrary opens one file and validates it in this order, before any plugin
// function is called: the file exists; it is an ELF shared object that the dynamic
// loader accepts; it exports the `ho2_plugin_manifest` alias; the manifest's magic
// and ABI version match this framework; so does its build fingerprint (compiler,
// dual ABI, Eigen version and alignment, ...). PluginRegistry gathers the libraries
// of the search path and creates plugins by kind and name.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ho2/abi.hpp"
#include "ho2/env_spec.hpp"
#include "ho2/plugin_ptr.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class Simulator;
class PolicyHead;
class InferenceEngine;
class Optimizer;
struct OptimizerContext;

// A declared setting, copied out of the plugin's descriptor.
// What a setting's strings name when the simulator decides which are valid (a
// SettingSpec's choices "@observation_groups" or "@tasks"); checked once the
// simulator is built (check_simulator_references in ho2/experiment_config.hpp).
enum class SettingRef { None, ObservationGroups, Tasks };

struct SettingInfo {
  std::string name;
  SettingType type = SettingType::Float;
  bool required = false;
  std::string default_toml;  // empty when required
  double min = 0;
  double max = 0;
  std::string meaning;
  std::vector<std::string> choices;  // empty: any value
  SettingRef refers_to = SettingRef::None;
};
using SettingSchema = std::vector<SettingInfo>;

// Copies a constexpr SettingSpec table (as plugins and the framework declare them).
SettingSchema make_schema(const SettingSpec* specs, std::uint32_t count);
const char* type_name(SettingType type);

struct PluginInfo {
  PluginKind kind = PluginKind::Simulator;
  std::string name;
  std::string version;
  std::string description;
  std::filesystem::path file;
  SettingSchema settings;
};

// The build fingerprint libho2.so was compiled with (HO2_BUILD_FINGERPRINT).
const BuildFingerprint& framework_fingerprint();
// The fields in which `plugin` differs from `framework`, in a fixed order, each as
// "EIGEN_MAX_ALIGN_BYTES = 16, this framework with 32"; empty when they agree.
std::vector<std::string> fingerprint_mismatches(const BuildFingerprint& plugin, const BuildFingerprint& framework);
// Every field on one line: "compiler = gcc, compiler major version = 12, ...".
std::string describe(const BuildFingerprint& fingerprint);

class PluginLibrary {
 public:
  // Opens and validates `file`; throws PluginFileMissing, NotASharedLibrary,
  // NotAnHo2Plugin or AbiMismatch (another ABI version or build fingerprint).
  static std::shared_ptr<PluginLibrary> open(const std::filesystem::path& file);

  const std::filesystem::path& file() const { return file_; }
  const std::string& framework_version() const { return framework_version_; }
  const BuildFingerprint& fingerprint() const { return fingerprint_; }
  const std::vector<PluginInfo>& plugins() const { return plugins_; }
  // nullptr when the library has no plugin of that kind and name.
  const PluginInfo* find(PluginKind kind, const std::string& name) const;

  // Factories. `settings` must already be validated against the plugin's schema
  // (resolve_settings). A factory that throws becomes FactoryError.
  PluginPtr<Simulator> create_simulator(const std::string& name, const Settings& settings) const;
  PluginPtr<PolicyHead> create_policy(const std::string& name, const Settings& settings, const EnvSpec& env,
                                      std::uint64_t seed) const;
  PluginPtr<InferenceEngine> create_inference(const std::string& name, const Settings& settings) const;
  PluginPtr<Optimizer> create_optimizer(const std::string& name, const Settings& settings,
                                        const OptimizerContext& context) const;

  struct Impl;

 private:
  explicit PluginLibrary(std::filesystem::path file);
  template <class T, class... Args>
  PluginPtr<T> create(const std::string& name, const Args&... args) const;

  std::filesystem::path file_;
  std::string framework_version_;
  BuildFingerprint fingerprint_{};
  std::vector<PluginInfo> plugins_;
  std::shared_ptr<Impl> impl_;  // the loaded library; every created object holds it
};

class PluginRegistry {
 public:
  // Search order: `config_paths` (the experiment's [plugins] paths), then the
  // entries of HO2_PLUGIN_PATH (':'-separated), then the build's and the install's
  // plugin folders. Entries may be folders (every libho2_*.so in them) or files.
  static std::vector<std::filesystem::path> search_path(const std::vector<std::filesystem::path>& config_paths = {});

  // Loads every plugin library of the search path. Files that fail to load are
  // errors (a broken plugin is never skipped silently); two plugins with the same
  // kind and name is DuplicatePlugin naming both files.
  explicit PluginRegistry(const std::vector<std::filesystem::path>& search_path);

  // Adds one library (e.g. `ho2 conformance FILE`); same duplicate rule.
  void add(std::shared_ptr<PluginLibrary> library);

  const std::vector<std::shared_ptr<PluginLibrary>>& libraries() const { return libraries_; }
  std::vector<const PluginInfo*> plugins() const;
  std::vector<const PluginInfo*> plugins(PluginKind kind) const;

  // The library providing kind/name; throws UnknownPlugin with "did you mean".
  const PluginLibrary& library(PluginKind kind, const std::string& name) const;
  const PluginInfo& info(PluginKind kind, const std::string& name) const;

 private:
  std::vector<std::shared_ptr<PluginLibrary>> libraries_;
};

}  // namespace ho2
