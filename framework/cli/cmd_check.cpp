// `ho2 check CONFIG`: validate an experiment file, build each of its plugins once (so
// that what only a built plugin knows is checked too: observation group and task
// names, a plugin's own refusals) and print the resolved config.
#include <iostream>

#include "commands.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/runtime/experiment.hpp"

namespace ho2 {

void add_check_command(CLI::App& app, Action& action) {
  struct Options {
    std::string config;
    std::vector<std::string> overrides;
    bool quiet = false;
    bool schema_only = false;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("check", "Validate an experiment file (every error at once) and print it resolved");
  cmd->add_option("config", opts->config, "experiment TOML file")->required();
  cmd->add_option("--set", opts->overrides, "override a setting: section.key=value (repeatable)");
  cmd->add_flag("-q,--quiet", opts->quiet, "print only errors");
  cmd->add_flag("--schema-only", opts->schema_only, "check the file against the plugins' schemas without building them");
  cmd->callback([&action, opts] {
    action = [opts] {
      const ExperimentConfig config = load_experiment(opts->config, opts->overrides);
      if (!opts->schema_only) Experiment(config).build_each_plugin();
      if (!opts->quiet) std::cout << config.resolved_toml();
      std::cerr << opts->config << ": ok\n";
      return kOk;
    };
  });
}

}  // namespace ho2
