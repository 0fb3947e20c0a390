#include "run_log.hpp"

#include <algorithm>
#include <sstream>

#include "ho2/errors.hpp"
#include "ho2/plugin_loader.hpp"

namespace ho2 {

std::vector<std::string> metrics_columns(const ExperimentConfig& config, const EnvSpec& env,
                                         const std::vector<MetricInfo>& optimizer_metrics, bool distributed) {
  std::vector<std::string> c = {"env_steps",         "learner_steps",      "wall_s",           "env_steps_per_s",
                                "learner_steps_per_s", "episodes",         "train_return_mean", "train_success_mean",
                                "switch_rate",       "blowups",            "replay_transitions", "eval_return_mean",
                                "eval_success_mean"};
  for (const auto& t : env.task_names) {
    c.push_back("eval_return_" + t);
    c.push_back("eval_success_" + t);
  }
  if (distributed) c.insert(c.end(), {"actor_ranks", "received_bytes_per_s", "policy_staleness_mean"});
  const std::size_t runtime_columns = c.size();
  for (const MetricInfo& m : optimizer_metrics) {
    if (const auto at = std::find(c.begin(), c.end(), m.name); at != c.end()) {
      const std::string& plugin = config.optimizer.plugin;
      const bool runtime = static_cast<std::size_t>(at - c.begin()) < runtime_columns;
      const std::string file = config.registry->library(PluginKind::Optimizer, plugin).file().string();
      throw PluginError(file, "optimizer plugin '" + plugin + "' (" + file + ") declares the metric '" + m.name + "' " +
                                  (runtime ? "that is one of the runtime's own metrics.csv columns" : "twice") +
                                  ": every metric needs a column of its own");
    }
    c.push_back(m.name);
  }
  return c;
}

RunLog::RunLog(const std::filesystem::path& dir, std::vector<std::string> columns, const std::vector<std::string>& tasks,
               bool distributed, std::int64_t budget, const CheckpointState* resume)
    : tasks_(tasks), budget_(budget),
      metrics_(dir / "metrics.csv", std::move(columns), resume != nullptr,
               resume ? static_cast<double>(resume->env_steps) : 0.0) {
  if (distributed)
    ranks_ = std::make_unique<MetricsLog>(
        dir / "actor_ranks.csv",
        std::vector<std::string>{"env_steps", "rank", "rank_env_steps", "policy_staleness_mean", "received_bytes"},
        resume != nullptr, resume ? static_cast<double>(resume->env_steps) : 0.0);
  if (!resume) return;
  row_stats_ = resume->row_stats;
  if (resume->pending_eval && !resume->evaluations.empty()) pending_eval_ = resume->evaluations.back();
  episodes_ = resume->episodes;
  blowups_ = resume->blowups;
  last_row_time_ = resume->wall_s;
  last_row_env_ = resume->env_steps;
  last_row_learner_ = resume->learner_steps;
}

void RunLog::add(const ActorStats& since_last) { row_stats_ += since_last; }

double RunLog::seconds_since_row(double wall_s) const { return std::max(1e-9, wall_s - last_row_time_); }

void RunLog::write(const Now& now, const std::map<std::string, double>& values, const EvalResult* latest) {
  std::map<std::string, double> row = values;
  const double dt = seconds_since_row(now.wall_s);
  episodes_ += row_stats_.episodes;
  blowups_ += row_stats_.blowups;
  row["env_steps"] = static_cast<double>(now.env_steps);
  row["learner_steps"] = static_cast<double>(now.learner_steps);
  row["wall_s"] = now.wall_s;
  row["env_steps_per_s"] = static_cast<double>(now.env_steps - last_row_env_) / dt;
  row["learner_steps_per_s"] = static_cast<double>(now.learner_steps - last_row_learner_) / dt;
  row["episodes"] = static_cast<double>(episodes_);
  if (row_stats_.episodes > 0) {
    row["train_return_mean"] = row_stats_.return_sum / static_cast<double>(row_stats_.episodes);
    row["train_success_mean"] = row_stats_.success_sum / static_cast<double>(row_stats_.episodes);
  }
  if (row_stats_.steps > 0)
    row["switch_rate"] = static_cast<double>(row_stats_.option_changes) / static_cast<double>(row_stats_.steps);
  row["blowups"] = static_cast<double>(blowups_);
  row["replay_transitions"] = static_cast<double>(now.replay_transitions);
  if (pending_eval_) {
    row["eval_return_mean"] = pending_eval_->mean_return();
    row["eval_success_mean"] = pending_eval_->mean_success();
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      row["eval_return_" + tasks_[k]] = pending_eval_->return_mean[k];
      row["eval_success_" + tasks_[k]] = pending_eval_->success_rate[k];
    }
    pending_eval_.reset();
  }
  metrics_.write(row);
  show_progress(now, row.at("env_steps_per_s"), row.at("learner_steps_per_s"), latest);
  row_stats_ = ActorStats{};
  last_row_time_ = now.wall_s;
  last_row_env_ = now.env_steps;
  last_row_learner_ = now.learner_steps;
}

void RunLog::write_rank_rows(const std::vector<RankRow>& rows, std::int64_t env_steps) {
  for (const RankRow& r : rows) {
    std::map<std::string, double> row = {{"env_steps", static_cast<double>(env_steps)},
                                         {"rank", r.rank},
                                         {"rank_env_steps", static_cast<double>(r.env_steps)},
                                         {"received_bytes", static_cast<double>(r.bytes)}};
    if (r.env_steps > 0) row["policy_staleness_mean"] = r.staleness_sum / static_cast<double>(r.env_steps);
    ranks_->write(row);
  }
}

void RunLog::show_progress(const Now& now, double env_rate, double learner_rate, const EvalResult* latest) {
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(0);
  line << "env " << now.env_steps << "/" << budget_ << " ("
       << 100.0 * static_cast<double>(now.env_steps) / static_cast<double>(budget_) << "%) | learner "
       << now.learner_steps << " | " << env_rate << " env/s " << learner_rate << " learn/s";
  line.precision(2);
  if (latest) line << " | eval return " << latest->mean_return() << " success " << latest->mean_success();
  line << " | ETA " << format_duration(env_rate > 0 ? static_cast<double>(budget_ - now.env_steps) / env_rate : -1);
  progress_.show(line.str());
}

void RunLog::save(CheckpointState& state) const {
  state.episodes = episodes_;
  state.blowups = blowups_;
  state.row_stats = row_stats_;
  state.pending_eval = pending_eval_.has_value();
}

}  // namespace ho2
