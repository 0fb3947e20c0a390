// `ho2 train`, `ho2 eval` and `ho2 analyze`: their arguments are parsed here; the
// machinery behind them lives in the training runtime and the option analysis.
#include <iostream>

#include "commands.hpp"
#include "ho2/errors.hpp"
#include "ho2/experiment_config.hpp"

namespace ho2 {

void add_train_command(CLI::App& app, Action& action) {
  struct Options {
    std::string config;
    std::string out;
    std::string resume;
    std::vector<std::string> overrides;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("train", "Train the experiment a TOML file composes");
  cmd->add_option("config", opts->config, "experiment TOML file");
  cmd->add_option("--out", opts->out, "run folder (default <output>/<name>-<timestamp>)");
  cmd->add_option("--resume", opts->resume, "continue the run in this folder from its last checkpoint");
  cmd->add_option("--set", opts->overrides, "override a setting: section.key=value (repeatable)");
  cmd->callback([&action, opts] {
    action = [opts] {
      if (opts->config.empty() && opts->resume.empty()) throw ConfigError({{"ho2 train", 0, 0, "", "give CONFIG or --resume RUN"}});
      if (!opts->config.empty()) load_experiment(opts->config, opts->overrides);  // fail early on a bad file
      throw Unavailable("ho2 train requires the training runtime (replay, actors, learner, checkpoints), "
                        "which is not part of this build yet");
      return kOk;
    };
  });
}

void add_eval_command(CLI::App& app, Action& action) {
  struct Options {
    std::string checkpoint;
    int episodes = 10;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("eval", "Run evaluation episodes of a checkpoint and print returns per task");
  cmd->add_option("checkpoint", opts->checkpoint, "checkpoint file or run folder")->required();
  cmd->add_option("--episodes", opts->episodes, "episodes per task")->check(CLI::PositiveNumber);
  cmd->callback([&action, opts] {
    action = [opts]() -> int {
      throw Unavailable("ho2 eval requires the training runtime's checkpoints, which are not part of this build yet");
    };
  });
}

void add_analyze_command(CLI::App& app, Action& action) {
  struct Options {
    std::vector<std::string> runs;
    int episodes = 100;
    bool compare = false;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("analyze", "Option analysis of trained runs (seed Table 2, Figure 10)");
  cmd->add_option("runs", opts->runs, "run folder(s) or checkpoint(s)")->required();
  cmd->add_option("--episodes", opts->episodes, "episodes per task")->check(CLI::PositiveNumber);
  cmd->add_flag("--compare", opts->compare, "aggregate several runs into one table (mean +- std over seeds)");
  cmd->callback([&action, opts] {
    action = [opts]() -> int {
      throw Unavailable("ho2 analyze requires the training runtime and the option analysis, which are not part of this build yet");
    };
  });
}

}  // namespace ho2
