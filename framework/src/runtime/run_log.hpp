#pragma once
// What a run writes as it goes (docs/experiments.md, "Run folders"): metrics.csv,
// one row per log interval, with the runtime's columns and then exactly the
// optimizer's declared metrics; a distributed run's actor_ranks.csv; the progress
// line. It keeps the row in progress (the actors' counters since the previous row,
// an evaluation not yet written) and the run's totals, which checkpoints carry.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ho2/experiment_config.hpp"
#include "ho2/runtime/actor.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/evaluator.hpp"
#include "ho2/runtime/metrics_log.hpp"
#include "remote_actors.hpp"

namespace ho2 {

// metrics.csv's columns. A PluginError when the optimizer declares a metric twice
// or one of the runtime's own names.
std::vector<std::string> metrics_columns(const ExperimentConfig& config, const EnvSpec& env,
                                         const std::vector<MetricInfo>& optimizer_metrics, bool distributed);

class RunLog {
 public:
  // In `dir`; a resumed run (`resume`) continues the checkpoint's row and totals.
  RunLog(const std::filesystem::path& dir, std::vector<std::string> columns, const std::vector<std::string>& tasks,
         bool distributed, std::int64_t budget, const CheckpointState* resume);

  void add(const ActorStats& since_last);
  void add(const EvalResult& evaluation) { pending_eval_ = evaluation; }
  bool eval_pending() const { return pending_eval_.has_value(); }
  bool row_pending(std::int64_t env_steps) const { return pending_eval_ || last_row_env_ != env_steps; }

  // The run as the row describes it.
  struct Now {
    std::int64_t env_steps = 0, learner_steps = 0, replay_transitions = 0;
    double wall_s = 0;
  };
  // Writes a row: the counters, `values` (the optimizer's means, the transport's
  // columns), the pending evaluation; `latest` is shown on the progress line.
  void write(const Now& now, const std::map<std::string, double>& values, const EvalResult* latest);
  // actor_ranks.csv: one row per actor rank.
  void write_rank_rows(const std::vector<RankRow>& rows, std::int64_t env_steps);
  double seconds_since_row(double wall_s) const;
  void finish() { progress_.finish(); }

  void save(CheckpointState& state) const;

 private:
  void show_progress(const Now& now, double env_rate, double learner_rate, const EvalResult* latest);

  std::vector<std::string> tasks_;
  std::int64_t budget_;
  MetricsLog metrics_;
  std::unique_ptr<MetricsLog> ranks_;
  ProgressLine progress_;
  ActorStats row_stats_;
  std::optional<EvalResult> pending_eval_;
  std::int64_t episodes_ = 0, blowups_ = 0;
  double last_row_time_ = 0;
  std::int64_t last_row_env_ = 0, last_row_learner_ = 0;
};

}  // namespace ho2
