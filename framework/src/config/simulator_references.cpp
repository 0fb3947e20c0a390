// Settings that name what only the built simulator knows: its observation groups
// and its tasks. A schema marks them with the choices "@observation_groups" or
// "@tasks" (ho2/abi.hpp); they are checked here, once the simulator's EnvSpec exists,
// with the place each name was written.
#include <algorithm>
#include <utility>

#include "ho2/experiment_config.hpp"
#include "ho2/text.hpp"

namespace ho2 {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::vector<std::string> group_names(const EnvSpec& env) {
  std::vector<std::string> names;
  for (const ObservationGroup& g : env.groups) names.push_back(g.name);
  for (const ImageGroup& g : env.images) names.push_back(g.name);
  return names;
}

std::vector<std::string> values_of(const Settings& settings, const SettingInfo& s) {
  if (s.type == SettingType::StringList) return settings.get_string_list(s.name);
  return {settings.get_string(s.name)};
}

void check_section(const ExperimentConfig& config, const std::string& section, const SettingSchema& schema,
                   const Settings& settings, const EnvSpec& env, std::vector<ConfigDiagnostic>& problems) {
  for (const SettingInfo& s : schema) {
    if (s.refers_to == SettingRef::None || !settings.has(s.name)) continue;
    const bool groups = s.refers_to == SettingRef::ObservationGroups;
    const std::vector<std::string> known = groups ? group_names(env) : env.task_names;
    const std::string what = groups ? "an observation group" : "a task";
    const std::string key = section + "." + s.name;
    std::vector<std::string> seen;
    for (const std::string& v : values_of(settings, s)) {
      if (std::find(known.begin(), known.end(), v) == known.end())
        problems.push_back(config.diagnostic(key, "'" + v + "' is not " + what + " of simulator '" +
                                                      config.simulator.plugin + "' (" + joined(known) + ")" +
                                                      did_you_mean(v, known)));
      else if (std::find(seen.begin(), seen.end(), v) != seen.end())
        problems.push_back(config.diagnostic(key, "'" + v + "' is listed twice"));
      seen.push_back(v);
    }
  }
}

}  // namespace

void check_simulator_references(const ExperimentConfig& config, const EnvSpec& env) {
  std::vector<ConfigDiagnostic> problems;
  check_section(config, "runner", runner_schema(), config.runner, env, problems);
  const std::pair<PluginKind, const PluginSection*> sections[] = {{PluginKind::Simulator, &config.simulator},
                                                                  {PluginKind::PolicyHead, &config.policy},
                                                                  {PluginKind::InferenceEngine, &config.inference},
                                                                  {PluginKind::Optimizer, &config.optimizer}};
  for (const auto& [kind, section] : sections)
    check_section(config, kind_name(kind), config.registry->info(kind, section->plugin).settings, section->settings,
                  env, problems);
  if (!problems.empty()) throw ConfigError(std::move(problems));
}

}  // namespace ho2
