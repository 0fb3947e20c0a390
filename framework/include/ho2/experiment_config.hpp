#pragma once
// Experiment files: one TOML file composes an experiment from plugins.
//
//   [experiment]  name, seed, output          (framework settings)
//   [plugins]     paths = ["dir", "lib.so"]   (searched before HO2_PLUGIN_PATH; relative
//                                             to the experiment file's folder)
//   [simulator]   plugin = "mujoco", then that plugin's settings
//   [policy]      plugin = "options", ...
//   [inference]   plugin = "forward", ...
//   [optimizer]   plugin = "mpo", ...
//   [runner]      framework settings of the training runtime
//   [transfer]    sequential transfer: parameters taken from an earlier run
//
// Every value is validated against the schema its plugin (or the framework)
// declares: unknown keys, wrong types, out-of-range values, unknown choices,
// missing required keys and unknown plugin names are all reported at once, each
// with file, line, column and key path, with "did you mean" for misspellings.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ho2/env_spec.hpp"
#include "ho2/errors.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

struct PluginSection {
  std::string plugin;  // plugin name
  Settings settings;   // validated, defaults filled in
};

// The framework's own sections.
const SettingSchema& experiment_schema();
const SettingSchema& runner_schema();
const SettingSchema& transfer_schema();

struct ExperimentConfig {
  std::filesystem::path file;
  Settings experiment;  // name, seed, output
  std::vector<std::filesystem::path> plugin_paths;
  PluginSection simulator;
  PluginSection policy;
  PluginSection inference;
  PluginSection optimizer;
  Settings runner;
  Settings transfer;  // from, reuse, fine_tune (ho2/runtime/transfer.hpp)
  std::shared_ptr<PluginRegistry> registry;  // the plugins the sections were checked against
  // Where each setting the file (or --set) gave was written, by dotted key.
  std::map<std::string, ConfigDiagnostic> places;

  // The fully resolved experiment (every default filled in), as TOML.
  std::string resolved_toml() const;
  // A diagnostic about `key` at the place it was written (the file, without a line,
  // for a default).
  ConfigDiagnostic diagnostic(const std::string& key, std::string message) const;
};

// Reads, overrides and validates an experiment file. `overrides` are
// "section.key=value" strings (value as a TOML literal; a bare word is a string).
// Throws ConfigError (all problems of the file) or a PluginError.
ExperimentConfig load_experiment(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

// The same for a config held in memory (the one a checkpoint embeds); `source`
// names it in diagnostics and anchors relative plugin paths.
ExperimentConfig load_experiment_text(const std::string& toml, const std::filesystem::path& source,
                                      const std::vector<std::string>& overrides = {});

// Checks the settings that name observation groups or tasks (SettingRef) against the
// built simulator's spec: every name must exist, none twice. Throws ConfigError with
// every problem at its place in the file.
void check_simulator_references(const ExperimentConfig& config, const EnvSpec& env);

// Validates "key=value" strings against one schema (for `ho2 conformance --set`);
// throws ConfigError.
Settings resolve_settings(const SettingSchema& schema, const std::string& section,
                          const std::vector<std::string>& assignments);

}  // namespace ho2
