// `ho2 train` and `ho2 eval`: their arguments are parsed here; the machinery
// behind them lives in the training runtime (framework/src/runtime).
#include <csignal>
#include <ctime>
#include <iostream>

#include "commands.hpp"
#include "ho2/errors.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/metrics_log.hpp"
#include "ho2/runtime/trainer.hpp"

namespace ho2 {

namespace {

// Ctrl-C (and SIGTERM) ask the run to stop and write its final checkpoint.
void on_signal(int) { request_stop(); }

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return buf;
}

void print_eval(const EvalResult& e, const std::vector<std::string>& tasks) {
  std::cout << "evaluation at " << e.env_steps << " env steps:\n";
  for (std::size_t k = 0; k < tasks.size(); ++k)
    std::cout << "  " << tasks[k] << ": return " << e.return_mean[k] << ", success " << e.success_rate[k] << "\n";
  std::cout << "  mean: return " << e.mean_return() << ", success " << e.mean_success() << "\n";
}

std::vector<std::string> task_names(const ExperimentConfig& config) { return Experiment(config).env().task_names; }

}  // namespace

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
  cmd->add_option("--resume", opts->resume, "continue the run in this folder from its newest checkpoint");
  cmd->add_option("--set", opts->overrides, "override a setting: section.key=value (repeatable)");
  cmd->callback([&action, opts] {
    action = [opts] {
      if (opts->config.empty() == opts->resume.empty())
        throw ConfigError({{"ho2 train", 0, 0, "", "give either CONFIG or --resume RUN"}});
      std::optional<CheckpointState> resume;
      std::filesystem::path run_dir;
      ExperimentConfig config;
      if (!opts->resume.empty()) {
        run_dir = opts->resume;
        const auto file = latest_checkpoint(run_dir);
        if (!file) throw CheckpointError(run_dir.string() + " has no checkpoint to resume from");
        resume = read_checkpoint(*file);
        config = load_experiment_text(resume->config_toml, run_dir / "config.toml", opts->overrides);
        std::cout << "resuming " << run_dir.string() << " from " << file->filename().string() << "\n";
      } else {
        config = load_experiment(opts->config, opts->overrides);
        run_dir = opts->out.empty() ? std::filesystem::path(config.experiment.get_string("output")) /
                                          (config.experiment.get_string("name") + "-" + timestamp())
                                    : std::filesystem::path(opts->out);
      }
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      std::cout << "run folder: " << run_dir.string() << "\n";
      const TrainSummary summary = train(config, run_dir, resume);
      std::cout << (summary.interrupted ? "stopped" : "finished") << " after " << summary.env_steps << " env steps, "
                << summary.learner_steps << " learner steps, " << format_duration(summary.wall_s) << "\n";
      if (summary.last_eval) print_eval(*summary.last_eval, task_names(config));
      std::cout << "checkpoint: " << summary.last_checkpoint.string() << "\n"
                << "metrics:    " << (run_dir / "metrics.csv").string() << "\n"
                << "plot:       " << (run_dir / "learning_curves.svg").string() << "\n";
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
  cmd->add_option("checkpoint", opts->checkpoint, "checkpoint file, or a run folder (its newest checkpoint)")->required();
  cmd->add_option("--episodes", opts->episodes, "episodes per task")->check(CLI::PositiveNumber);
  cmd->callback([&action, opts] {
    action = [opts] {
      const auto file = latest_checkpoint(opts->checkpoint);
      if (!file) throw CheckpointError(opts->checkpoint + " is no checkpoint and holds none");
      const CheckpointState state = read_checkpoint(*file);
      const auto source = file->parent_path().parent_path() / "config.toml";
      const EvalResult result = evaluate_checkpoint(state, source, opts->episodes);
      std::cout << "checkpoint: " << file->string() << "\n";
      print_eval(result, task_names(load_experiment_text(state.config_toml, source)));
      return kOk;
    };
  });
}

}  // namespace ho2
