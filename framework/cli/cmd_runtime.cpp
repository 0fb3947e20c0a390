// `ho2 train` and `ho2 eval`: their arguments are parsed here; the machinery
// behind them lives in the training runtime (framework/src/runtime).
#include <csignal>
#include <ctime>
#include <iostream>

#include "commands.hpp"
#include "ho2/errors.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/distributed.hpp"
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

namespace {

struct TrainOptions {
  std::string config;
  std::string out;
  std::string resume;
  std::vector<std::string> overrides;
};

// The experiment every rank reads first: it says whether the run is distributed.
// A resumed run's is the config.toml its run folder holds.
ExperimentConfig deciding_experiment(const TrainOptions& o) {
  if (o.resume.empty()) return load_experiment(o.config, o.overrides);
  const std::filesystem::path file = std::filesystem::path(o.resume) / "config.toml";
  if (!std::filesystem::exists(file)) throw CheckpointError(o.resume + " is no run folder (it has no config.toml)");
  return load_experiment(file, o.overrides);
}

// What `ho2 train` runs: the experiment (the checkpoint's, on --resume), its folder.
DistributedRun prepare_run(const TrainOptions& o, const ExperimentConfig& deciding) {
  DistributedRun run;
  if (!o.resume.empty()) {
    run.run_dir = o.resume;
    const auto file = latest_checkpoint(run.run_dir);
    if (!file) throw CheckpointError(run.run_dir.string() + " has no checkpoint to resume from");
    run.resume = read_checkpoint(*file);
    run.config = load_experiment_text(run.resume->config_toml, run.run_dir / "config.toml", o.overrides);
    std::cout << "resuming " << run.run_dir.string() << " from " << file->filename().string() << "\n";
  } else {
    run.config = deciding;
    run.run_dir = o.out.empty() ? std::filesystem::path(deciding.experiment.get_string("output")) /
                                      (deciding.experiment.get_string("name") + "-" + timestamp())
                                : std::filesystem::path(o.out);
  }
  std::cout << "run folder: " << run.run_dir.string() << "\n";
  return run;
}

void print_summary(const TrainSummary& summary, const DistributedRun& run) {
  std::cout << (summary.interrupted ? "stopped" : "finished") << " after " << summary.env_steps << " env steps, "
            << summary.learner_steps << " learner steps, " << format_duration(summary.wall_s) << "\n";
  if (summary.last_eval) print_eval(*summary.last_eval, task_names(run.config));
  std::cout << "checkpoint: " << summary.last_checkpoint.string() << "\n"
            << "metrics:    " << (run.run_dir / "metrics.csv").string() << "\n"
            << "plot:       " << (run.run_dir / "learning_curves.svg").string() << "\n";
}

// runner.distributed = "mpi" under mpirun/srun: rank 0 trains, the others act.
int train_on_ranks(const TrainOptions& o, const ExperimentConfig& deciding) {
  DistributedRun run;
  const RankOutcome outcome = train_distributed(deciding, [&] {
    run = prepare_run(o, deciding);
    return run;
  });
  if (!outcome.summary) return outcome.exit_code;
  print_summary(*outcome.summary, run);
  return kOk;
}

}  // namespace

void add_train_command(CLI::App& app, Action& action) {
  auto opts = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand("train", "Train the experiment a TOML file composes");
  cmd->add_option("config", opts->config, "experiment TOML file");
  cmd->add_option("--out", opts->out, "run folder (default <output>/<name>-<timestamp>)");
  cmd->add_option("--resume", opts->resume, "continue the run in this folder from its newest checkpoint");
  cmd->add_option("--set", opts->overrides, "override a setting: section.key=value (repeatable)");
  cmd->callback([&action, opts] {
    action = [opts] {
      if (opts->config.empty() == opts->resume.empty())
        throw ConfigError({{"ho2 train", 0, 0, "", "give either CONFIG or --resume RUN"}});
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      const ExperimentConfig deciding = deciding_experiment(*opts);
      if (deciding.runner.get_string("distributed") == "mpi") return train_on_ranks(*opts, deciding);
      if (const int ranks = launched_ranks(); ranks > 1)
        throw ConfigError({deciding.diagnostic(
            "runner.distributed", "this process is one of " + std::to_string(ranks) +
                                      " an MPI launcher started, but the run is not distributed: set "
                                      "runner.distributed = \"mpi\" (docs/distributed.md), or start one process")});
      const DistributedRun run = prepare_run(*opts, deciding);
      print_summary(train(run.config, run.run_dir, run.resume), run);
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
