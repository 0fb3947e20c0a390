#pragma once
// The training runtime: actors, learner, evaluation, metrics, plots, checkpoints.
//
// async mode (the HO2 paper's setting, appendix B.1): N actor threads step their simulators with a
// policy copy refreshed every `policy_refresh` steps; a learner thread keeps the
// ratio of learner to environment steps (actors wait when they run more than 100
// learner steps ahead of it); the main thread evaluates, logs and checkpoints. sync mode: one thread interleaves the same work in a fixed order,
// so a seed gives bit-identical metrics, and a resumed run equals an uninterrupted
// one (checkpoints wait for every actor's episode to end, and carry the replay
// when `checkpoint_replay` is on).
#include <atomic>
#include <filesystem>
#include <optional>

#include "ho2/experiment_config.hpp"
#include "ho2/runtime/checkpoint.hpp"

namespace ho2 {

struct TrainSummary {
  std::int64_t env_steps = 0;
  std::int64_t learner_steps = 0;
  double wall_s = 0;
  bool interrupted = false;  // stopped by a signal or the time limit
  std::optional<EvalResult> last_eval;
  std::filesystem::path last_checkpoint;
};

// Runs (or, with `resume`, continues) the experiment in `run_dir`. A misbehaving
// plugin ends it with a PluginFault, a checkpoint that cannot be written with a
// WriteError, the newest checkpoint left whole (docs/reliability.md); a call that
// outlives runner.step_timeout_s ends the process, exit status 1.
TrainSummary train(const ExperimentConfig& config, const std::filesystem::path& run_dir,
                   const std::optional<CheckpointState>& resume = std::nullopt);

// Asks a running train() to stop at the next step and write a final checkpoint
// (what SIGINT and SIGTERM do). Safe to call from a signal handler.
void request_stop();
// True once request_stop() was called since the run began (an actor rank of a
// distributed run stops stepping on it and waits for rank 0's stop).
bool stop_requested();

// Evaluates a checkpoint with the experiment it embeds (`ho2 eval`); `observer`
// sees every step (`ho2 analyze`).
EvalResult evaluate_checkpoint(const CheckpointState& checkpoint, const std::filesystem::path& config_file,
                               int episodes_per_task, const EvalObserver& observer = {});

}  // namespace ho2
