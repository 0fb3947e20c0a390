#pragma once
// The learner's side of a distributed run (docs/distributed.md): actors that run in
// other processes, as the trainer (trainer.cpp) hosts them. The trainer is the
// LearnerEndpoint; the transport (distributed/, MPI) is the RemoteActors, which
// calls the endpoint from its own thread as messages arrive.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ho2/runtime/actor_messages.hpp"
#include "ho2/runtime/trainer.hpp"

namespace ho2 {

class LearnerEndpoint {
 public:
  virtual ~LearnerEndpoint() = default;
  virtual const EnvSpec& env() const = 0;
  // A finished episode an actor rank sent: into the replay (and statistics).
  virtual void deliver(const Episode& episode, std::size_t message_bytes) = 0;
  // An actor rank's steps since its previous report.
  virtual void report(const ActorReport& report, std::size_t message_bytes) = 0;
  // Env steps all actor ranks together may have taken by now: the budget, and once
  // learning runs the learner_steps_per_env_step ratio (actors wait for credit).
  virtual std::int64_t steps_allowed() const = 0;
  // The published policy's version; its parameters (serialised) when newer than `have`.
  virtual std::int64_t published_version() const = 0;
  virtual ParamsMessage published_params() const = 0;
  // An evaluation an actor rank ran (runner.evaluate_on = "actor_rank").
  virtual void evaluated(const EvalResult& result) = 0;
  // A fault on an actor rank or in the transport: ends the run as a plugin's fault would.
  virtual void fail(const std::string& message) = 0;
};

// One actor rank's share of a metrics row (actor_ranks.csv): since the previous row.
struct RankRow {
  int rank = 0;
  std::int64_t env_steps = 0;
  double staleness_sum = 0;  // over those steps, learner steps behind the version acted with
  std::int64_t bytes = 0;    // of the frames it sent
};

class RemoteActors {
 public:
  virtual ~RemoteActors() = default;
  virtual int ranks() const = 0;  // actor ranks
  // Every actor rank's row since the previous call (called from the trainer's thread).
  virtual std::vector<RankRow> take_rows() = 0;
  // Asks actor rank 1 to evaluate the newest published policy, labelled `env_steps`
  // (sent with those parameters; answered through LearnerEndpoint::evaluated).
  virtual void request_evaluation(std::int64_t env_steps) = 0;
  // Starts serving `learner` from a thread of its own.
  virtual void start(LearnerEndpoint& learner) = 0;
  // Tells every actor rank to stop, takes what they still send, checks their
  // goodbyes, and returns when all have said goodbye (or a deadline passed).
  virtual void stop() = 0;
};

// train() with the actors in `remote` (runner.distributed = "mpi", rank 0).
TrainSummary train_with_remote_actors(const ExperimentConfig& config, const std::filesystem::path& run_dir,
                                      const std::optional<CheckpointState>& resume, RemoteActors& remote);

}  // namespace ho2
