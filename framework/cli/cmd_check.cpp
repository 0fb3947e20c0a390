// `ho2 check CONFIG`: validate an experiment file and print the resolved config.
#include <iostream>

#include "commands.hpp"
#include "ho2/experiment_config.hpp"

namespace ho2 {

void add_check_command(CLI::App& app, Action& action) {
  struct Options {
    std::string config;
    std::vector<std::string> overrides;
    bool quiet = false;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("check", "Validate an experiment file (every error at once) and print it resolved");
  cmd->add_option("config", opts->config, "experiment TOML file")->required();
  cmd->add_option("--set", opts->overrides, "override a setting: section.key=value (repeatable)");
  cmd->add_flag("-q,--quiet", opts->quiet, "print only errors");
  cmd->callback([&action, opts] {
    action = [opts] {
      const ExperimentConfig config = load_experiment(opts->config, opts->overrides);
      if (!opts->quiet) std::cout << config.resolved_toml();
      std::cerr << opts->config << ": ok\n";
      return kOk;
    };
  });
}

}  // namespace ho2
