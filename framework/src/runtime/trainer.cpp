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

#include "actor_pool.hpp"
#include "faults.hpp"
#include "learner.hpp"
#include "policy_store.hpp"
#include "remote_actors.hpp"
#include "replay_capacity.hpp"
#include "run_log.hpp"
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
  if (!remote && config.runner.get_string("evaluate_on") == "actor_rank")
    throw ConfigError({config.diagnostic("runner.evaluate_on",
                                         "\"actor_rank\" evaluates on an actor rank of a distributed run: set "
                                         "runner.distributed = \"mpi\" or remove the setting")});
  if (remote && config.runner.get_string("mode") == "sync")
    throw ConfigError({config.diagnostic("runner.mode", "a distributed run is async: set runner.mode = \"async\"")});
}

// One run: the scheduler of its roles. The learner (learner.hpp) steps and
// publishes into the policy store the actors (actor_pool.hpp: threads here, or the
// actor ranks of a distributed run through LearnerEndpoint) and the evaluation copy;
// the run log (run_log.hpp) writes its rows. Run decides when each acts, in the
// mode's order, and assembles checkpoints from their parts.
class Run final : private LearnerEndpoint, private ActorHost {
 public:
  Run(const ExperimentConfig& config, const std::filesystem::path& dir, const std::optional<CheckpointState>& resume,
      RemoteActors* remote)
      : experiment_(config), dir_(dir), runner_(experiment_.config().runner), env_(experiment_.env()),
        replay_(env_, replay_capacity_that_fits(experiment_.config(), env_)), normalization_(runner_, env_.observation_size),
        intake_(replay_, normalization_.statistics()), remote_(remote),
        evaluate_remotely_(remote && runner_.get_string("evaluate_on") == "actor_rank"),
        published_(experiment_.make_policy()),
        evaluator_(experiment_, static_cast<int>(runner_.get_int("eval_episodes")),
                   runner_.get_string("eval_action") == "mean"),
        // A distributed run's actors live on the other ranks (runner.actors on each).
        actors_(experiment_, remote ? 0 : static_cast<int>(runner_.get_int("actors")), 0, intake_) {
    check_distribution(config, remote_ != nullptr);
    set_num_threads(static_cast<int>(runner_.get_int("learner_threads")));
    learner_ = std::make_unique<Learner>(experiment_, replay_, normalization_, resume.has_value());
    // Before anything is written: throws on a clash.
    std::vector<std::string> columns = metrics_columns(config, env_, learner_->metric_info(), remote_ != nullptr);
    if (resume) restore(*resume);
    learner_->publish(published_);
    actors_.copy_policy(published_);
    std::filesystem::create_directories(dir_ / "checkpoints");
    write_file_atomically(dir_ / "config.toml", config.resolved_toml());
    log_ = std::make_unique<RunLog>(dir_, std::move(columns), env_.task_names, remote_ != nullptr,
                                    runner_.get_int("env_steps"), resume ? &*resume : nullptr);
    watchdog_ = std::make_unique<Watchdog>(runner_.get_float("step_timeout_s"), watched_places(),
                                           [this](const std::string& report) { end_hung_run(report); });
    actors_.watch(*watchdog_);
  }

  TrainSummary run() {
    const std::int64_t budget = runner_.get_int("env_steps");
    next_eval_ = next_multiple(env_steps_, runner_.get_int("eval_every"));
    next_log_ = next_multiple(env_steps_, runner_.get_int("log_every"));
    next_checkpoint_ = next_multiple(env_steps_, runner_.get_int("checkpoint_every"));
    start_ = Clock::now();
    TrainSummary summary;
    try {
      if (runner_.get_string("mode") == "sync") run_sync(budget);
      else run_async(budget);
      take_remote_evaluations();
      summary.interrupted = g_stop.load() || time_up();
      if (evaluations_.empty() || evaluations_.back().env_steps != env_steps_) evaluate();
      if (log_->row_pending(env_steps_)) log_row();
      log_->finish();
      summary.last_checkpoint = checkpoint();
    } catch (...) {
      log_->finish();
      rethrow_with("", "; " + checkpoint_note());
    }
    summary.env_steps = env_steps_;
    summary.learner_steps = learner_->steps();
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
  std::int64_t refresh_every() const { return runner_.get_int("policy_refresh"); }

  // ---- faults (docs/reliability.md) ----
  // The watchdog's places: each actor, the learner, the evaluation.
  std::vector<WatchedPlace> watched_places() const {
    const ExperimentConfig& c = experiment_.config();
    const std::string acting = "simulator plugin '" + c.simulator.plugin + "', policy plugin '" + c.policy.plugin +
                               "', inference plugin '" + c.inference.plugin + "'";
    std::vector<WatchedPlace> places;
    for (std::size_t i = 0; i < actors_.size(); ++i)
      places.push_back({"actor " + std::to_string(i), "env step", "its step (" + acting + ")"});
    places.push_back({"the learner", "learner step", "the step of optimizer plugin '" + learner_->plugin() + "'"});
    places.push_back({"the evaluation", "env step", "a step (" + acting + ")"});
    return places;
  }
  std::size_t learner_place() const { return actors_.size(); }
  std::size_t evaluation_place() const { return actors_.size() + 1; }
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

  // ---- when the learner steps ----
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
    const std::int64_t done = learner_->steps();
    if (ratio <= 0 || done == 0) return step;
    return std::max<std::int64_t>(0, step - static_cast<std::int64_t>(std::ceil(static_cast<double>(done) / ratio)));
  }

  // ---- periodic work ----
  void periodic(bool sync) {
    if (env_steps_ >= next_eval_) {
      if (evaluate_remotely_) remote_->request_evaluation(env_steps_);
      else evaluate();
      next_eval_ = next_multiple(env_steps_, runner_.get_int("eval_every"));
    }
    take_remote_evaluations();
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
    published_.copy_to(evaluator_);  // only the copy is locked: the episodes run unlocked
    // Watched step by step: the observer sees each step begin.
    Watchdog::Call call(*watchdog_, evaluation_place(), env_steps_);
    record(evaluator_.run(env_steps_, [&](const EvalStep&) { call.restart(env_steps_); }));
  }
  // Each evaluation in a metrics row of its own: one still waiting for its row gets it now.
  void record(const EvalResult& evaluation) {
    if (log_->eval_pending()) log_row();
    evaluations_.push_back(evaluation);
    log_->add(evaluation);
    write_learning_curves(dir_ / "learning_curves.svg", experiment_.config().experiment.get_string("name"),
                          env_.task_names, evaluations_);
  }
  // Those an actor rank ran since the last call: in the first metrics row after they
  // arrived, at the env step each was asked for in learning_curves.svg.
  void take_remote_evaluations() {
    std::vector<EvalResult> arrived;
    {
      std::lock_guard lock(remote_mutex_);
      arrived.swap(remote_evaluations_);
    }
    for (const EvalResult& e : arrived) record(e);
  }
  // What the actors here and on other ranks counted since the last drain.
  ActorStats drain_actor_stats() {
    ActorStats stats = actors_.drain_stats();
    std::lock_guard lock(remote_mutex_);
    stats += remote_row_.stats;
    remote_row_.stats = ActorStats{};
    return stats;
  }
  void log_row() {
    log_->add(drain_actor_stats());
    const double now = wall();
    std::map<std::string, double> values = learner_->take_metric_means();
    if (remote_) add_distributed_columns(values, log_->seconds_since_row(now));
    log_->write({env_steps_, learner_->steps(), static_cast<std::int64_t>(replay_.transitions()), now}, values,
                evaluations_.empty() ? nullptr : &evaluations_.back());
  }
  // The transport's share of a row: its ranks, what they sent, how old their policy
  // was; and each rank's own row in actor_ranks.csv.
  void add_distributed_columns(std::map<std::string, double>& row, double dt) {
    {
      std::lock_guard lock(remote_mutex_);
      row["actor_ranks"] = remote_->ranks();
      row["received_bytes_per_s"] = static_cast<double>(remote_row_.bytes) / dt;
      if (remote_row_.steps > 0)
        row["policy_staleness_mean"] = remote_row_.staleness_sum / static_cast<double>(remote_row_.steps);
      remote_row_ = RemoteRow{};
    }
    log_->write_rank_rows(remote_->take_rows(), env_steps_);
  }

  // ---- checkpoints ----
  std::filesystem::path checkpoint() {
    CheckpointState s;
    s.config_toml = experiment_.config().resolved_toml();
    s.env_steps = env_steps_;
    log_->add(drain_actor_stats());
    log_->save(s);
    s.learn_start = learn_start_;
    s.wall_s = wall();
    learner_->save(s, failure_);
    actors_.save(s);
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
    learn_start_ = s.learn_start;
    wall_offset_ = s.wall_s;  // wall time continues across resumes
    learner_->restore(s);
    actors_.restore(s);
    normalization_.restore(s);
    if (s.replay.empty()) {
      learn_start_ = -1;  // without its replay, learning restarts once min_replay is refilled
    } else {
      std::istringstream rep(s.replay);
      try {
        replay_.load(rep, learner_->num_options());
      } catch (const std::exception& e) {
        throw CheckpointError(std::string("the checkpoint's replay does not fit this experiment: ") + e.what());
      }
    }
    evaluations_ = s.evaluations;
  }

  // ---- sync: one thread, a fixed order ----
  void run_sync(std::int64_t budget) {
    bool draining = false;  // a checkpoint is due: let every episode end first
    while (env_steps_ < budget && !should_stop()) {
      bool stepped = false;
      for (std::size_t i = 0; i < actors_.size() && env_steps_ < budget; ++i) {
        if (draining && actors_.actor(i).at_episode_boundary()) continue;
        actors_.step(i, env_steps_ + 1, published_, refresh_every());
        ++env_steps_;
        stepped = true;
        maybe_start_learning();
        while (learner_->steps() < learner_steps_due()) {
          learner_->step(*watchdog_, learner_place());
          learner_->publish(published_);
        }
        periodic(true);
      }
      if (!draining && env_steps_ >= next_checkpoint_) draining = true;
      if (draining && (!stepped || actors_.all_at_boundary())) {
        checkpoint();
        next_checkpoint_ = next_multiple(env_steps_, runner_.get_int("checkpoint_every"));
        draining = false;
        actors_.copy_policy(published_);  // a resumed run starts its actors from it; so does this one
      }
    }
  }

  // ---- async: actor threads, a learner thread, the main thread's periodic work ----
  // The first exception of any thread stops them all; the main thread rethrows it.
  void run_async(std::int64_t budget) {
    learn_start_atomic_ = learn_start_;
    claimed_steps_ = env_steps_;
    threads_done_ = false;
    {
      ThreadGroup threads(threads_done_);
      for (std::size_t i = 0; i < actors_.size(); ++i)
        threads.spawn([this, i] { run_or_fail([&] { actors_.run_thread(i, *this, published_, refresh_every()); }); });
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
  // In a catch block: the exception becomes the run's failure and stops the threads.
  void capture_failure() {
    failure_.capture_current();
    threads_done_ = true;
  }
  // Work of an actor or the learner thread; its exception becomes the run's failure.
  bool run_or_fail(const std::function<void()>& work) {
    try {
      work();
      return true;
    } catch (...) {
      capture_failure();
      return false;
    }
  }
  void learner_loop(std::int64_t budget) {
    const double ratio = runner_.get_float("learner_steps_per_env_step");
    while (!threads_done_.load(std::memory_order_relaxed)) {
      const std::int64_t start = learn_start_atomic_.load();
      const bool behind = start >= 0 && learner_->steps() < static_cast<std::int64_t>(std::floor(
                                                                  static_cast<double>(std::min(claimed_steps_.load(), budget) - start) * ratio));
      if (!behind) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      learner_->step(*watchdog_, learner_place(), &failure_);
      learner_->publish(published_);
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

  // ---- the actor threads' host (ActorHost) ----
  // Once learning runs, actors wait while the environment is more than kRatioSlack
  // learner steps ahead of the ratio.
  Claim claim() override {
    const double ratio = runner_.get_float("learner_steps_per_env_step");
    if (const std::int64_t start = learn_start_atomic_.load(); start >= 0 && ratio > 0 &&
        static_cast<double>(claimed_steps_.load() - start) * ratio > static_cast<double>(learner_->steps()) + kRatioSlack)
      return {Claim::Wait};
    const std::int64_t step = claimed_steps_.fetch_add(1);
    if (step >= runner_.get_int("env_steps")) return {Claim::Done};
    return {Claim::Step, step + 1};
  }
  void stepped(std::size_t, std::int64_t) override { start_learning_when_filled(); }
  void actor_failed() override { capture_failure(); }
  bool stopping() const override { return threads_done_.load(std::memory_order_relaxed); }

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
      std::lock_guard lock(remote_mutex_);
      remote_row_.bytes += message_bytes;
    }
    start_learning_when_filled();
  }
  void report(const ActorReport& r, std::size_t message_bytes) override {
    {
      std::lock_guard lock(remote_mutex_);
      remote_row_.stats += r.stats;
      remote_row_.bytes += message_bytes;
      remote_row_.steps += r.steps;
      // Each step's staleness: the learner steps since the version it acted with.
      remote_row_.staleness_sum += static_cast<double>(r.steps) * static_cast<double>(learner_->steps()) - r.version_sum;
    }
    claimed_steps_ += r.steps;
  }
  std::int64_t steps_allowed() const override {
    const std::int64_t budget = runner_.get_int("env_steps");
    const double ratio = runner_.get_float("learner_steps_per_env_step");
    const std::int64_t start = learn_start_atomic_.load();
    if (start < 0 || ratio <= 0) return budget;
    const double ahead = (static_cast<double>(learner_->steps()) + kRatioSlack) / ratio;
    return std::min<std::int64_t>(budget, start + static_cast<std::int64_t>(std::floor(ahead)));
  }
  void evaluated(const EvalResult& result) override {
    std::lock_guard lock(remote_mutex_);
    remote_evaluations_.push_back(result);
  }
  std::int64_t published_version() const override { return published_.version(); }
  ParamsMessage published_params() const override { return published_.message(); }
  void fail(const std::string& message) override {
    try {
      throw PluginFault(message);  // run() adds what the run leaves on disk
    } catch (...) {
      capture_failure();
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
  bool evaluate_remotely_;  // runner.evaluate_on = "actor_rank"
  PolicyStore published_;  // the learner's policy as actors and the evaluation use it
  Evaluator evaluator_;
  ActorPool actors_;
  std::unique_ptr<Learner> learner_;
  std::unique_ptr<RunLog> log_;
  std::vector<EvalResult> evaluations_;

  std::int64_t env_steps_ = 0, learn_start_ = -1;
  std::atomic<std::int64_t> learn_start_atomic_{-1};  // learn_start_ as the actor threads read it
  std::atomic<std::int64_t> claimed_steps_{0};       // async: env steps the actor threads have taken on
  std::atomic<bool> threads_done_{false};            // async: tells the actor and learner threads to stop
  std::int64_t next_eval_ = 0, next_log_ = 0, next_checkpoint_ = 0;
  double wall_offset_ = 0;
  Clock::time_point start_;
  // What remote actors sent since the last metrics row (under remote_mutex_).
  struct RemoteRow {
    ActorStats stats;
    std::size_t bytes = 0;
    std::int64_t steps = 0;
    double staleness_sum = 0;
  } remote_row_;
  std::vector<EvalResult> remote_evaluations_;  // arrived, not yet recorded (under remote_mutex_)
  std::mutex remote_mutex_;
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
  load_checkpoint_parameters(policy->parameters(), checkpoint.policy, "policy");
  Evaluator evaluator(experiment, episodes_per_task, config.runner.get_string("eval_action") == "mean");
  evaluator.set_parameters(policy->parameters(),
                           checkpoint_policy_scaling(checkpoint, config.runner, experiment.env().observation_size));
  return evaluator.run(checkpoint.env_steps, observer);
}

}  // namespace ho2
