#pragma once
// The actors one process hosts: the trainer's actor threads, or an actor rank's of a
// distributed run. Each actor has the lock its thread holds for a step (so the host's
// main thread can drain its counters or checkpoint it between two steps) and its own
// policy refresh schedule; run_thread() is the loop of an actor thread, and the host
// says through ActorHost which env steps it may take.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ho2/runtime/actor.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "policy_store.hpp"
#include "run_threads.hpp"
#include "watchdog.hpp"

namespace ho2 {

// What hosts an actor thread: the env steps it may take, what follows a step, what
// ends the thread.
class ActorHost {
 public:
  struct Claim {
    enum Kind { Step, Wait, Done } kind;
    std::int64_t step = 0;  // Step: the env step taken, counted from 1
  };
  virtual ~ActorHost() = default;
  virtual Claim claim() = 0;
  // After each step of `actor`, which acted with the policy of `version`.
  virtual void stepped(std::size_t actor, std::int64_t version) = 0;
  // In a catch block, still under the actor's lock (a checkpoint sees the failure).
  virtual void actor_failed() = 0;
  virtual bool stopping() const = 0;
};

class ActorPool {
 public:
  // `count` actors numbered from `first_index` among all of the run's actors (their
  // seeds derive from it); episodes go to `sink`. A failure names "actor i at env step
  // s<steps_of>: ".
  ActorPool(const Experiment& experiment, int count, int first_index, EpisodeSink& sink, std::string steps_of = "");

  std::size_t size() const { return actors_.size(); }
  Actor& actor(std::size_t i) { return *actors_[i]; }
  // Watches every step of actor i at the watchdog's place i.
  void watch(Watchdog& watchdog) { watchdog_ = &watchdog; }

  // Actor i's step `step` (counted from 1), refreshing its policy from `policy` every
  // `refresh_every` steps first. Throws what the step throws, with the actor named.
  void step(std::size_t i, std::int64_t step, const PolicyStore& policy, std::int64_t refresh_every);
  // An actor thread: steps actor i as `host` allows until it says done or stops.
  void run_thread(std::size_t i, ActorHost& host, const PolicyStore& policy, std::int64_t refresh_every);

  // Between steps (each actor's lock taken in turn):
  ActorStats drain_stats();
  bool all_at_boundary() const;
  // Every actor acts with `policy` from now on, its refresh schedule restarted.
  void copy_policy(const PolicyStore& policy);
  void save(CheckpointState& state);
  // The actors the checkpoint and this pool have in common continue their random
  // streams; further ones start as a fresh run's actors of their index would.
  void restore(const CheckpointState& state);
  // Every actor's Actor::start_stream_at(env_steps): those of a resumed actor rank.
  void start_streams_at(std::int64_t env_steps);

 private:
  void refresh(std::size_t i, const PolicyStore& policy, std::int64_t refresh_every);

  std::vector<std::unique_ptr<Actor>> actors_;
  std::vector<std::unique_ptr<ActorLock>> locks_;
  std::vector<std::int64_t> since_refresh_, acting_version_;
  std::string steps_of_;
  Watchdog* watchdog_ = nullptr;
};

}  // namespace ho2
