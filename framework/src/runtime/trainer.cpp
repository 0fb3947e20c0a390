#include "ho2/runtime/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "faults.hpp"
#include "remote_actors.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/errors.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/runtime/actor.hpp"
#include "ho2/runtime/atomic_file.hpp"
#include "ho2/runtime/episode_sink.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/learning_curve_plot.hpp"
#include "ho2/runtime/metrics_log.hpp"
#include "ho2/runtime/replay.hpp"
#include "ho2/runtime/transfer.hpp"
#include "ho2/threads.hpp"
#include "run_normalization.hpp"
#include "run_threads.hpp"
#include "watchdog.hpp"

namespace ho2 {
namespace {

std::atomic<bool> g_stop{false};

std::string save_params(const ParameterSet& p) {
  std::ostringstream out;
  save_parameters(p, out);
  return out.str();
}

void load_params(ParameterSet& p, const std::string& blob, const char* what) {
  std::istringstream in(blob);
  try {
    load_parameters(p, in);
  } catch (const SerializationError& e) {
    throw CheckpointError(std::string("the checkpoint's ") + what + " does not fit this experiment's policy: " + e.what());
  }
}

using Clock = std::chrono::steady_clock;

// Once learning runs, actors wait while the environment is more than this many
// learner steps ahead of the learner_steps_per_env_step ratio (as Acme's
// SampleToInsertRatio), so a fast simulator cannot flood the replay with data the
// learner never fits.
constexpr double kRatioSlack = 100;

// The setting that asks for remote actors must come with them, and they run async.
void check_distribution(const ExperimentConfig& config, bool remote) {
  const bool wanted = config.runner.get_string("distributed") == "mpi";
  if (wanted && !remote)
    throw ConfigError({config.diagnostic("runner.distributed",
                                         "\"mpi\" needs an MPI launch of 2 or more ranks, e.g. `mpirun -n 3 ho2 train "
                                         "CONFIG` (docs/distributed.md); remove the setting to train in one process")});
  if (remote && config.runner.get_string("mode") == "sync")
    throw ConfigError({config.diagnostic("runner.mode", "a distributed run is async: set runner.mode = \"async\"")});
}

// Everything one run owns, in the order it is built.
class Run final : private LearnerEndpoint {
 public:
  Run(const ExperimentConfig& config, const std::filesystem::path& dir, const std::optional<CheckpointState>& resume,
      RemoteActors* remote)
      : experiment_(config), dir_(dir), runner_(experiment_.config().runner), env_(experiment_.env()),
        replay_(env_, runner_.get_int("replay_capacity")), normalization_(runner_, env_.observation_size),
        intake_(replay_, normalization_.statistics()), remote_(remote),
        policy_(experiment_.make_policy()),
        target_policy_(experiment_.make_policy()), published_(experiment_.make_policy()),
        inference_(experiment_.make_inference()),
        evaluator_(experiment_, static_cast<int>(runner_.get_int("eval_episodes")),
                   runner_.get_string("eval_action") == "mean"),
        learner_rng_(Rng(experiment_.seed()).split(0x1ea7)) {
    check_distribution(config, remote_ != nullptr);
    set_num_threads(static_cast<int>(runner_.get_int("learner_threads")));
    // [transfer]: before the optimizer and the target policy see the parameters.
    const TransferResult t = apply_transfer(experiment_.config().transfer, policy_->parameters(), resume.has_value());
    if (!t.checkpoint.empty())
      std::cerr << "transfer: " << t.taken.size() << " parameters from " << t.checkpoint.string()
                << (t.frozen ? " (frozen)\n" : " (fine-tuned)\n");
    if (!resume) normalization_.adopt(t);
    target_policy_->parameters().copy_from(policy_->parameters());
    optimizer_ = experiment_.make_optimizer(experiment_.optimizer_context(*policy_, *target_policy_, *inference_));
    optimizer_metrics_ = optimizer_->metric_info();
    const std::vector<std::string> csv_columns = columns();  // before anything is written: throws on a clash
    // A distributed run's actors live on the other ranks (runner.actors on each).
    const int actors = remote_ ? 0 : static_cast<int>(runner_.get_int("actors"));
    for (int i = 0; i < actors; ++i) {
      actors_.push_back(std::make_unique<Actor>(experiment_, i, intake_));
      actor_locks_.push_back(std::make_unique<ActorLock>());
    }
    if (resume) restore(*resume);
    publish();
    for (auto& a : actors_) a->policy().copy_parameters(published_->parameters(), published_scaling_);
    std::filesystem::create_directories(dir_ / "checkpoints");
    write_file_atomically(dir_ / "config.toml", config.resolved_toml());
    metrics_ = std::make_unique<MetricsLog>(dir_ / "metrics.csv", csv_columns, resume.has_value(),
                                            static_cast<double>(env_steps_));
    if (remote_)
      rank_metrics_ = std::make_unique<MetricsLog>(
          dir_ / "actor_ranks.csv",
          std::vector<std::string>{"env_steps", "rank", "rank_env_steps", "policy_staleness_mean", "received_bytes"},
          resume.has_value(), static_cast<double>(env_steps_));
    watchdog_ = std::make_unique<Watchdog>(runner_.get_float("step_timeout_s"), watched_places(),
                                           [this](const std::string& report) { end_hung_run(report); });
  }

  TrainSummary run() {
    const std::int64_t budget = runner_.get_int("env_steps");
    next_eval_ = next_multiple(env_steps_, runner_.get_int("eval_every"));
    next_log_ = next_multiple(env_steps_, runner_.get_int("log_every"));
    next_checkpoint_ = next_multiple(env_steps_, runner_.get_int("checkpoint_every"));
    start_ = Clock::now();
    last_row_time_ = wall_offset_;
    last_row_env_ = env_steps_;
    last_row_learner_ = learner_steps_;
    TrainSummary summary;
    try {
      if (runner_.get_string("mode") == "sync") run_sync(budget);
      else run_async(budget);
      summary.interrupted = g_stop.load() || time_up();
      if (evaluations_.empty() || evaluations_.back().env_steps != env_steps_) evaluate();
      if (pending_eval_ || last_row_env_ != env_steps_) log_row();
      progress_.finish();
      summary.last_checkpoint = checkpoint();
    } catch (...) {
      progress_.finish();
      rethrow_with("", "; " + checkpoint_note());
    }
    summary.env_steps = env_steps_;
    summary.learner_steps = learner_steps_;
    summary.wall_s = wall();
    summary.last_eval = evaluations_.back();
    return summary;
  }

 private:
  static std::int64_t next_multiple(std::int64_t now, std::int64_t every) { return (now / every + 1) * every; }
  double wall() const { return wall_offset_ + std::chrono::duration<double>(Clock::now() - start_).count(); }
  bool time_up() const {
    const double limit = runner_.get_float("time_limit_s");
    return limit > 0 && wall() >= limit;
  }
  bool should_stop() const { return g_stop.load() || time_up(); }

  // ---- faults (docs/reliability.md) ----
  // The watchdog's places: each actor, the learner, the evaluation.
  std::vector<WatchedPlace> watched_places() const {
    const ExperimentConfig& c = experiment_.config();
    const std::string acting = "simulator plugin '" + c.simulator.plugin + "', policy plugin '" + c.policy.plugin +
                               "', inference plugin '" + c.inference.plugin + "'";
    std::vector<WatchedPlace> places;
    for (std::size_t i = 0; i < actors_.size(); ++i)
      places.push_back({"actor " + std::to_string(i), "env step", "its step (" + acting + ")"});
    places.push_back({"the learner", "learner step", "the step of optimizer plugin '" + c.optimizer.plugin + "'"});
    places.push_back({"the evaluation", "env step", "a step (" + acting + ")"});
    return places;
  }
  std::size_t learner_place() const { return actors_.size(); }
  std::size_t evaluation_place() const { return actors_.size() + 1; }
  static std::string learner_at(std::int64_t step) { return "the learner at learner step " + std::to_string(step); }
  // What a failed run leaves: checkpoints are only ever written whole, and none after a fault.
  std::string checkpoint_note() const {
    const auto newest = latest_checkpoint(dir_);
    return newest ? "the run has ended; its newest checkpoint is " + newest->string()
                  : "the run has ended without a checkpoint";
  }
  // The watchdog's report of a call that has not returned. Such a call can be neither
  // stopped nor its thread joined, so the process ends here with status 1 (the `ho2`
  // program's run-time failure); metrics.csv is flushed at every row and checkpoints
  // are written atomically, so what is on disk is whole.
  [[noreturn]] void end_hung_run(const std::string& report) const {
    std::fflush(stdout);
    std::cerr << "\nerror: " << report << "; " << checkpoint_note() << std::endl;
    std::_Exit(1);
  }

  std::vector<std::string> columns() const {
    std::vector<std::string> c = {"env_steps",         "learner_steps",      "wall_s",           "env_steps_per_s",
                                  "learner_steps_per_s", "episodes",         "train_return_mean", "train_success_mean",
                                  "switch_rate",       "blowups",            "replay_transitions", "eval_return_mean",
                                  "eval_success_mean"};
    for (const auto& t : env_.task_names) {
      c.push_back("eval_return_" + t);
      c.push_back("eval_success_" + t);
    }
    if (remote_) c.insert(c.end(), {"actor_ranks", "received_bytes_per_s", "policy_staleness_mean"});
    const std::size_t runtime_columns = c.size();
    for (const MetricInfo& m : optimizer_metrics_) {
      if (const auto at = std::find(c.begin(), c.end(), m.name); at != c.end()) {
        const std::string& plugin = experiment_.config().optimizer.plugin;
        const bool runtime = static_cast<std::size_t>(at - c.begin()) < runtime_columns;
        const std::string file = experiment_.config().registry->library(PluginKind::Optimizer, plugin).file().string();
        throw PluginError(file, "optimizer plugin '" + plugin + "' (" + file + ") declares the metric '" + m.name + "' " +
                              (runtime ? "that is one of the runtime's own metrics.csv columns" : "twice") +
                              ": every metric needs a column of its own");
      }
      c.push_back(m.name);
    }
    return c;
  }

  // ---- learner ----
  std::int64_t learner_steps_due() const {
    if (learn_start_ < 0) return 0;
    return static_cast<std::int64_t>(
        std::floor(static_cast<double>(env_steps_ - learn_start_) * runner_.get_float("learner_steps_per_env_step")));
  }
  void maybe_start_learning() {
    if (learn_start_ < 0 && replay_.transitions() >= runner_.get_int("min_replay"))
      learn_start_ = learning_start_for(env_steps_);
  }
  // The env step the learner's due steps count from when learning starts at `step`.
  // The learner steps already done (a run resumed without its replay) count as due
  // from then on: otherwise the learner would wait until the ratio had earned them
  // again, while the actors, held only by that ratio, ran on without it.
  std::int64_t learning_start_for(std::int64_t step) const {
    const double ratio = runner_.get_float("learner_steps_per_env_step");
    const std::int64_t done = learner_steps_;
    if (ratio <= 0 || done == 0) return step;
    return std::max<std::int64_t>(0, step - static_cast<std::int64_t>(std::ceil(static_cast<double>(done) / ratio)));
  }
  // One optimizer step. A step that throws, or leaves a metric or a parameter
  // non-finite, ends the run before anything (actors, checkpoints) sees its result.
  void learner_step() {
    replay_.sample(static_cast<int>(runner_.get_int("segment_length")), static_cast<int>(runner_.get_int("batch_size")),
                   learner_rng_, batch_);
    normalization_.normalize_batch(batch_.observations);
    const std::int64_t step = learner_steps_ + 1;
    const std::string& optimizer = experiment_.config().optimizer.plugin;
    Metrics m;
    try {
      const Watchdog::Call call(*watchdog_, learner_place(), step);
      m = optimizer_->step(batch_);
    } catch (const std::exception& e) {
      throw plugin_threw(learner_at(step), "optimizer", optimizer, "step", e);
    }
    if (const std::string why = non_finite_step(m, policy_->parameters(), target_policy_->parameters()); !why.empty())
      throw PluginFault(learner_at(step) + ": optimizer plugin '" + optimizer + "' " + why);
    std::lock_guard lock(stats_mutex_);
    for (const auto& [k, v] : m) {
      metric_sums_[k] += v;
    }
    ++metric_count_;
    ++learner_steps_;
  }
  void publish() {
    std::lock_guard lock(publish_mutex_);
    published_->parameters().copy_from(policy_->parameters());
    published_scaling_ = normalization_.policy_scaling();
    published_version_ = learner_steps_;
  }

  // ---- actors ----
  // Actor i's step, the run's env step `step` (counted from 1).
  void step_actor(std::size_t i, std::int64_t step) {
    const Watchdog::Call call(*watchdog_, i, step);
    try {
      actors_[i]->step();
    } catch (...) {
      rethrow_with("actor " + std::to_string(i) + " at env step " + std::to_string(step) + ": ", "");
    }
  }
  void refresh(Actor& actor, std::int64_t& since_refresh) {
    if (++since_refresh < runner_.get_int("policy_refresh")) return;
    since_refresh = 0;
    std::lock_guard lock(publish_mutex_);
    actor.policy().copy_parameters(published_->parameters(), published_scaling_);
  }
  void drain_actor_stats() {
    for (std::size_t i = 0; i < actors_.size(); ++i) {
      const auto lock = actor_locks_[i]->take();
      row_stats_ += actors_[i]->take_stats();
    }
    std::lock_guard lock(stats_mutex_);
    row_stats_ += remote_row_.stats;
    remote_row_.stats = ActorStats{};
  }

  // ---- periodic work ----
  void periodic(bool sync) {
    if (env_steps_ >= next_eval_) {
      evaluate();
      next_eval_ = next_multiple(env_steps_, runner_.get_int("eval_every"));
    }
    if (env_steps_ >= next_log_) {
      log_row();
      next_log_ = next_multiple(env_steps_, runner_.get_int("log_every"));
    }
    if (!sync && env_steps_ >= next_checkpoint_) {
      checkpoint();
      next_checkpoint_ = next_multiple(env_steps_, runner_.get_int("checkpoint_every"));
    }
  }
  void evaluate() {
    {
      std::lock_guard lock(publish_mutex_);  // only the copy: the episodes run unlocked
      evaluator_.set_parameters(published_->parameters(), published_scaling_);
    }
    // Watched step by step: the observer sees each step begin.
    Watchdog::Call call(*watchdog_, evaluation_place(), env_steps_);
    evaluations_.push_back(evaluator_.run(env_steps_, [&](const EvalStep&) { call.restart(env_steps_); }));
    pending_eval_ = true;
    write_learning_curves(dir_ / "learning_curves.svg", experiment_.config().experiment.get_string("name"),
                          env_.task_names, evaluations_);
  }
  void log_row() {
    drain_actor_stats();
    std::map<std::string, double> row;
    const double now = wall();
    const double dt = std::max(1e-9, now - last_row_time_);
    episodes_ += row_stats_.episodes;
    blowups_ += row_stats_.blowups;
    row["env_steps"] = static_cast<double>(env_steps_);
    row["learner_steps"] = static_cast<double>(learner_steps_);
    row["wall_s"] = now;
    row["env_steps_per_s"] = static_cast<double>(env_steps_ - last_row_env_) / dt;
    row["learner_steps_per_s"] = static_cast<double>(learner_steps_ - last_row_learner_) / dt;
    row["episodes"] = static_cast<double>(episodes_);
    if (row_stats_.episodes > 0) {
      row["train_return_mean"] = row_stats_.return_sum / static_cast<double>(row_stats_.episodes);
      row["train_success_mean"] = row_stats_.success_sum / static_cast<double>(row_stats_.episodes);
    }
    if (row_stats_.steps > 0)
      row["switch_rate"] = static_cast<double>(row_stats_.option_changes) / static_cast<double>(row_stats_.steps);
    row["blowups"] = static_cast<double>(blowups_);
    row["replay_transitions"] = static_cast<double>(replay_.transitions());
    if (remote_) add_distributed_columns(row, dt);
    if (pending_eval_) {
      const EvalResult& e = evaluations_.back();
      row["eval_return_mean"] = e.mean_return();
      row["eval_success_mean"] = e.mean_success();
      for (std::size_t k = 0; k < env_.task_names.size(); ++k) {
        row["eval_return_" + env_.task_names[k]] = e.return_mean[k];
        row["eval_success_" + env_.task_names[k]] = e.success_rate[k];
      }
      pending_eval_ = false;
    }
    {
      std::lock_guard lock(stats_mutex_);
      // Only the declared metrics: an undeclared name cannot overwrite a runtime column.
      for (const MetricInfo& m : optimizer_metrics_)
        if (const auto it = metric_sums_.find(m.name); it != metric_sums_.end())
          row[m.name] = it->second / static_cast<double>(std::max<std::int64_t>(1, metric_count_));
      metric_sums_.clear();
      metric_count_ = 0;
    }
    metrics_->write(row);
    show_progress(row);
    row_stats_ = ActorStats{};
    last_row_time_ = now;
    last_row_env_ = env_steps_;
    last_row_learner_ = learner_steps_;
  }
  // The transport's share of a row: its ranks, what they sent, how old their policy
  // was; and each rank's own row in actor_ranks.csv.
  void add_distributed_columns(std::map<std::string, double>& row, double dt) {
    {
      std::lock_guard lock(stats_mutex_);
      row["actor_ranks"] = remote_->ranks();
      row["received_bytes_per_s"] = static_cast<double>(remote_row_.bytes) / dt;
      if (remote_row_.steps > 0)
        row["policy_staleness_mean"] = remote_row_.staleness_sum / static_cast<double>(remote_row_.steps);
      remote_row_ = RemoteRow{};
    }
    for (const RankRow& r : remote_->take_rows()) {
      std::map<std::string, double> rank_row = {{"env_steps", static_cast<double>(env_steps_)},
                                                {"rank", r.rank},
                                                {"rank_env_steps", static_cast<double>(r.env_steps)},
                                                {"received_bytes", static_cast<double>(r.bytes)}};
      if (r.env_steps > 0) rank_row["policy_staleness_mean"] = r.staleness_sum / static_cast<double>(r.env_steps);
      rank_metrics_->write(rank_row);
    }
  }
  void show_progress(const std::map<std::string, double>& row) {
    const std::int64_t budget = runner_.get_int("env_steps");
    const double rate = row.at("env_steps_per_s");
    std::ostringstream line;
    line.setf(std::ios::fixed);
    line.precision(0);
    line << "env " << env_steps_ << "/" << budget << " (" << 100.0 * static_cast<double>(env_steps_) / static_cast<double>(budget)
         << "%) | learner " << learner_steps_ << " | " << rate << " env/s " << row.at("learner_steps_per_s")
         << " learn/s";
    line.precision(2);
    if (!evaluations_.empty())
      line << " | eval return " << evaluations_.back().mean_return() << " success " << evaluations_.back().mean_success();
    line << " | ETA " << format_duration(rate > 0 ? static_cast<double>(budget - env_steps_) / rate : -1);
    progress_.show(line.str());
  }

  std::filesystem::path checkpoint() {
    CheckpointState s;
    s.config_toml = experiment_.config().resolved_toml();
    s.env_steps = env_steps_;
    drain_actor_stats();
    s.episodes = episodes_;
    s.blowups = blowups_;
    s.row_stats = row_stats_;
    s.pending_eval = pending_eval_;
    s.learn_start = learn_start_;
    s.wall_s = wall();
    {
      std::lock_guard lock(learner_mutex_);  // a consistent learner: no step in flight
      // Its counter and random stream with its parameters: the learner thread
      // advances all of them within one step.
      s.learner_steps = learner_steps_;
      s.learner_rng = learner_rng_.state();
      // Async: a fault of the learner or of an actor drained above is raised by now;
      // it ends the run instead of a checkpoint of what it may have left half done.
      if (failure_.raised()) failure_.rethrow();
      // Never a non-finite parameter on disk: a run resumed from it would be lost. (A
      // learner step that made one has ended the run already; this is the last guard.)
      if (const std::string why = non_finite_step({}, policy_->parameters(), target_policy_->parameters()); !why.empty())
        throw PluginFault("checkpoint at env step " + std::to_string(env_steps_) + " not written: optimizer plugin '" +
                          experiment_.config().optimizer.plugin + "' " + why);
      s.policy = save_params(policy_->parameters());
      s.target_policy = save_params(target_policy_->parameters());
      std::ostringstream opt;
      optimizer_->save(opt);
      s.optimizer = opt.str();
      normalization_.save(s);
    }
    {
      std::lock_guard lock(stats_mutex_);
      s.metric_sums.assign(metric_sums_.begin(), metric_sums_.end());
      s.metric_count = metric_count_;
    }
    for (std::size_t i = 0; i < actors_.size(); ++i) {
      const auto lock = actor_locks_[i]->take();
      s.actor_rngs.push_back(actors_[i]->rng_state());
      s.actor_episodes.push_back(actors_[i]->episode_count());
    }
    if (runner_.get_bool("checkpoint_replay")) {
      std::ostringstream rep;
      replay_.save(rep);
      s.replay = rep.str();
    }
    s.evaluations = evaluations_;
    const auto file = checkpoint_path(dir_, env_steps_);
    try {
      write_checkpoint(file, s);
    } catch (...) {
      rethrow_with("checkpoint at env step " + std::to_string(env_steps_) + ": ", "");
    }
    return file;
  }
  void restore(const CheckpointState& s) {
    check_checkpoint_fits(s, env_);  // evaluations and rows index the experiment's tasks
    env_steps_ = s.env_steps;
    learner_steps_ = s.learner_steps;
    episodes_ = s.episodes;
    blowups_ = s.blowups;
    learn_start_ = s.learn_start;
    wall_offset_ = s.wall_s;  // wall time continues across resumes
    learner_rng_.set_state(s.learner_rng);
    load_params(policy_->parameters(), s.policy, "policy");
    load_params(target_policy_->parameters(), s.target_policy, "target policy");
    std::istringstream opt(s.optimizer);
    try {
      optimizer_->load(opt);
    } catch (const std::exception& e) {
      throw CheckpointError(std::string("the checkpoint's optimizer state does not fit this experiment: ") + e.what());
    }
    restore_actors(s);
    normalization_.restore(s);
    if (s.replay.empty()) {
      learn_start_ = -1;  // without its replay, learning restarts once min_replay is refilled
    } else {
      std::istringstream rep(s.replay);
      try {
        replay_.load(rep, policy_->num_options());
      } catch (const std::exception& e) {
        throw CheckpointError(std::string("the checkpoint's replay does not fit this experiment: ") + e.what());
      }
    }
    evaluations_ = s.evaluations;
    row_stats_ = s.row_stats;
    metric_sums_ = std::map<std::string, double>(s.metric_sums.begin(), s.metric_sums.end());
    metric_count_ = s.metric_count;
    pending_eval_ = s.pending_eval;
  }

  // The actors the checkpoint and this run have in common continue their random
  // streams; further ones start as a fresh run's actors of their index would. (A run
  // resumed with another actor count continues, but no longer equals an
  // uninterrupted one.)
  void restore_actors(const CheckpointState& s) {
    const std::size_t kept = std::min(s.actor_rngs.size(), actors_.size());
    for (std::size_t i = 0; i < kept; ++i) actors_[i]->restore(s.actor_rngs[i], s.actor_episodes[i]);
    if (s.actor_rngs.size() != actors_.size())
      std::cerr << "resume: the checkpoint has " << s.actor_rngs.size() << " actors, this run " << actors_.size()
                << (actors_.size() > kept ? "; the new ones start fresh\n" : "; the others' random states are dropped\n");
  }

  // ---- the two modes ----
  void run_sync(std::int64_t budget) {
    std::vector<std::int64_t> since_refresh(actors_.size(), 0);
    bool draining = false;  // a checkpoint is due: let every episode end first
    while (env_steps_ < budget && !should_stop()) {
      bool stepped = false;
      for (std::size_t i = 0; i < actors_.size() && env_steps_ < budget; ++i) {
        if (draining && actors_[i]->at_episode_boundary()) continue;
        refresh(*actors_[i], since_refresh[i]);
        step_actor(i, env_steps_ + 1);
        ++env_steps_;
        stepped = true;
        maybe_start_learning();
        while (learner_steps_ < learner_steps_due()) {
          learner_step();
          publish();
        }
        periodic(true);
      }
      if (!draining && env_steps_ >= next_checkpoint_) draining = true;
      if (draining && (!stepped || all_at_boundary())) {
        checkpoint();
        next_checkpoint_ = next_multiple(env_steps_, runner_.get_int("checkpoint_every"));
        draining = false;
        // A resumed run starts its actors from the published policy; so does this one.
        for (std::size_t i = 0; i < actors_.size(); ++i) {
          actors_[i]->policy().copy_parameters(published_->parameters(), published_scaling_);
          since_refresh[i] = 0;
        }
      }
    }
  }
  bool all_at_boundary() const {
    for (const auto& a : actors_)
      if (!a->at_episode_boundary()) return false;
    return true;
  }

  // An actor thread, a learner thread, and the main thread's periodic work. The first
  // exception of any thread stops them all; the main thread rethrows it.
  void run_async(std::int64_t budget) {
    learn_start_atomic_ = learn_start_;
    claimed_steps_ = env_steps_;
    threads_done_ = false;
    {
      ThreadGroup threads(threads_done_);
      for (std::size_t i = 0; i < actors_.size(); ++i)
        threads.spawn([this, i, budget] { run_or_fail([&] { actor_loop(i, budget); }); });
      threads.spawn([this, budget] { run_or_fail([&] { learner_loop(budget); }); });
      const RemoteSession remote(remote_, *this);
      while (!failure_.raised()) {
        env_steps_ = std::min(claimed_steps_.load(), budget);
        learn_start_ = learn_start_atomic_.load();  // for checkpoints
        periodic(false);
        if (env_steps_ >= budget || should_stop()) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    if (failure_.raised()) failure_.rethrow();
    env_steps_ = std::min(claimed_steps_.load(), budget);
    learn_start_ = learn_start_atomic_.load();
  }
  // Work of an actor or the learner thread; its exception becomes the run's failure
  // and stops the threads. A step runs under its lock, so the failure is raised before
  // the lock is released: a checkpoint, which takes the locks, sees it.
  bool run_or_fail(const std::function<void()>& work) {
    try {
      work();
      return true;
    } catch (...) {
      failure_.capture_current();
      threads_done_ = true;
      return false;
    }
  }
  void actor_loop(std::size_t i, std::int64_t budget) {
    const double ratio = runner_.get_float("learner_steps_per_env_step");
    std::int64_t since_refresh = 0;
    while (!threads_done_.load(std::memory_order_relaxed)) {
      if (const std::int64_t start = learn_start_atomic_.load(); start >= 0 && ratio > 0 &&
          static_cast<double>(claimed_steps_.load() - start) * ratio >
              static_cast<double>(learner_steps_.load()) + kRatioSlack) {
        std::this_thread::sleep_for(std::chrono::microseconds(100));
        continue;
      }
      const std::int64_t step = claimed_steps_.fetch_add(1);
      if (step >= budget) break;
      refresh(*actors_[i], since_refresh);
      {
        std::lock_guard lock(actor_locks_[i]->mutex);
        if (!run_or_fail([&] { step_actor(i, step + 1); })) return;
      }
      actor_locks_[i]->let_main_thread_in();
      start_learning_when_filled();
    }
  }
  // Learning starts at the step the replay first holds min_replay transitions: the
  // steps all actors have claimed by then, not the calling actor's own step, which
  // other actors may have passed while their episodes filled the replay.
  void start_learning_when_filled() {
    std::int64_t not_started = -1;
    if (learn_start_atomic_.load() < 0 && replay_.transitions() >= runner_.get_int("min_replay"))
      learn_start_atomic_.compare_exchange_strong(
          not_started, learning_start_for(std::min(claimed_steps_.load(), runner_.get_int("env_steps"))));
  }

  // ---- remote actors (LearnerEndpoint), called from the transport's thread ----
  // Starts the transport with the async threads and stops it on every way out.
  class RemoteSession {
   public:
    RemoteSession(RemoteActors* remote, LearnerEndpoint& learner) : remote_(remote) {
      if (remote_) remote_->start(learner);
    }
    ~RemoteSession() {
      if (remote_) remote_->stop();
    }
    RemoteSession(const RemoteSession&) = delete;
    RemoteSession& operator=(const RemoteSession&) = delete;

   private:
    RemoteActors* remote_;
  };
  const EnvSpec& env() const override { return env_; }
  void deliver(const Episode& episode, std::size_t message_bytes) override {
    intake_.deliver(episode);
    {
      std::lock_guard lock(stats_mutex_);
      remote_row_.bytes += message_bytes;
    }
    start_learning_when_filled();
  }
  void report(const ActorReport& r, std::size_t message_bytes) override {
    {
      std::lock_guard lock(stats_mutex_);
      remote_row_.stats += r.stats;
      remote_row_.bytes += message_bytes;
      remote_row_.steps += r.steps;
      // Each step's staleness: the learner steps since the version it acted with.
      remote_row_.staleness_sum += static_cast<double>(r.steps) * static_cast<double>(learner_steps_.load()) - r.version_sum;
    }
    claimed_steps_ += r.steps;
  }
  std::int64_t steps_allowed() const override {
    const std::int64_t budget = runner_.get_int("env_steps");
    const double ratio = runner_.get_float("learner_steps_per_env_step");
    const std::int64_t start = learn_start_atomic_.load();
    if (start < 0 || ratio <= 0) return budget;
    const double ahead = (static_cast<double>(learner_steps_.load()) + kRatioSlack) / ratio;
    return std::min<std::int64_t>(budget, start + static_cast<std::int64_t>(std::floor(ahead)));
  }
  std::int64_t published_version() const override {
    std::lock_guard lock(publish_mutex_);
    return published_version_;
  }
  ParamsMessage published_params() const override {
    std::lock_guard lock(publish_mutex_);
    return {published_version_, published_scaling_, save_params(published_->parameters())};
  }
  void fail(const std::string& message) override {
    try {
      throw PluginFault(message);  // run() adds what the run leaves on disk
    } catch (...) {
      failure_.capture_current();
    }
    threads_done_ = true;
  }
  void learner_loop(std::int64_t budget) {
    const double ratio = runner_.get_float("learner_steps_per_env_step");
    while (!threads_done_.load(std::memory_order_relaxed)) {
      bool stepped = false;
      {
        std::lock_guard lock(learner_mutex_);
        if (const std::int64_t start = learn_start_atomic_.load(); start >= 0) {
          const std::int64_t due = static_cast<std::int64_t>(
              std::floor(static_cast<double>(std::min(claimed_steps_.load(), budget) - start) * ratio));
          if (learner_steps_ < due) {
            if (!run_or_fail([&] { learner_step(); })) return;
            stepped = true;
          }
        }
      }
      if (stepped) publish();
      else std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }

  Experiment experiment_;
  std::filesystem::path dir_;
  const Settings& runner_;
  const EnvSpec& env_;
  ReplayBuffer replay_;
  RunNormalization normalization_;
  ReplayIntake intake_;
  RemoteActors* remote_;  // a distributed run's actor ranks; null: the actors are threads here
  PluginPtr<PolicyHead> policy_, target_policy_, published_;
  ObservationScaling published_scaling_;  // the observation scaling published_ was trained with
  std::int64_t published_version_ = 0;    // the learner steps published_ had seen
  PluginPtr<InferenceEngine> inference_;
  PluginPtr<Optimizer> optimizer_;
  std::vector<MetricInfo> optimizer_metrics_;  // its metric_info(): the last columns of metrics.csv
  std::vector<std::unique_ptr<Actor>> actors_;
  std::vector<std::unique_ptr<ActorLock>> actor_locks_;  // one per actor: its step vs. stats and checkpoints
  Evaluator evaluator_;
  Rng learner_rng_;
  SegmentBatch batch_;
  std::unique_ptr<MetricsLog> metrics_;
  std::unique_ptr<MetricsLog> rank_metrics_;  // actor_ranks.csv of a distributed run
  ProgressLine progress_;
  std::vector<EvalResult> evaluations_;
  bool pending_eval_ = false;

  std::int64_t env_steps_ = 0, episodes_ = 0, blowups_ = 0, learn_start_ = -1;
  std::atomic<std::int64_t> learner_steps_{0};  // written by the learner thread, read by the main thread
  std::atomic<std::int64_t> learn_start_atomic_{-1};  // learn_start_ as the actor threads read it
  std::atomic<std::int64_t> claimed_steps_{0};       // async: env steps the actor threads have taken on
  std::atomic<bool> threads_done_{false};            // async: tells the actor and learner threads to stop
  std::int64_t next_eval_ = 0, next_log_ = 0, next_checkpoint_ = 0;
  double wall_offset_ = 0, last_row_time_ = 0;
  std::int64_t last_row_env_ = 0, last_row_learner_ = 0;
  Clock::time_point start_;
  ActorStats row_stats_;
  // What remote actors sent since the last metrics row (under stats_mutex_).
  struct RemoteRow {
    ActorStats stats;
    std::size_t bytes = 0;
    std::int64_t steps = 0;
    double staleness_sum = 0;
  } remote_row_;
  std::map<std::string, double> metric_sums_;
  std::int64_t metric_count_ = 0;
  std::mutex learner_mutex_, stats_mutex_;
  mutable std::mutex publish_mutex_;
  FirstFailure failure_;  // async: the first exception of an actor or the learner thread
  // Last: its thread reads what the members above hold, and is joined first.
  std::unique_ptr<Watchdog> watchdog_;
};

}  // namespace

void request_stop() { g_stop.store(true); }
bool stop_requested() { return g_stop.load(); }

TrainSummary train(const ExperimentConfig& config, const std::filesystem::path& run_dir,
                   const std::optional<CheckpointState>& resume) {
  g_stop.store(false);
  Run run(config, run_dir, resume, nullptr);
  return run.run();
}

TrainSummary train_with_remote_actors(const ExperimentConfig& config, const std::filesystem::path& run_dir,
                                      const std::optional<CheckpointState>& resume, RemoteActors& remote) {
  g_stop.store(false);
  Run run(config, run_dir, resume, &remote);
  return run.run();
}

EvalResult evaluate_checkpoint(const CheckpointState& checkpoint, const std::filesystem::path& config_file,
                               int episodes_per_task, const EvalObserver& observer) {
  const ExperimentConfig config = load_experiment_text(checkpoint.config_toml, config_file);
  Experiment experiment(config);
  auto policy = experiment.make_policy();
  load_params(policy->parameters(), checkpoint.policy, "policy");
  Evaluator evaluator(experiment, episodes_per_task, config.runner.get_string("eval_action") == "mean");
  evaluator.set_parameters(policy->parameters(),
                           checkpoint_policy_scaling(checkpoint, config.runner, experiment.env().observation_size));
  return evaluator.run(checkpoint.env_steps, observer);
}

}  // namespace ho2
