// runner.distributed = "mpi": which part this rank plays (docs/distributed.md).
#include <iostream>

#include "../../byte_codec.hpp"
#include "../../remote_actors.hpp"
#include "actor_rank.hpp"
#include "ho2/runtime/distributed.hpp"
#include "learner_hub.hpp"

namespace ho2 {
namespace {

// Env steps of credit a rank gets at a time, per actor thread it runs.
constexpr std::int64_t kCreditPerActor = 64;

// Rank 0's experiment and starting env step, as the actor ranks receive them. An
// empty message: rank 0 could not start, and the actor ranks end.
std::string startup_message(const DistributedRun& run) {
  ByteWriter w;
  w.pod(run.resume ? run.resume->env_steps : std::int64_t{0});
  w.bytes(run.config.resolved_toml());
  return std::move(w.str());
}

std::optional<TrainSummary> run_learner_rank(const MpiSession& session, const std::function<DistributedRun()>& prepare) {
  DistributedRun run;
  std::string startup;
  try {
    run = prepare();
    startup = startup_message(run);
  } catch (...) {
    startup.clear();
    session.broadcast(startup);
    throw;
  }
  session.broadcast(startup);
  LearnerHub hub(session, kCreditPerActor * run.config.runner.get_int("actors"));
  return train_with_remote_actors(run.config, run.run_dir, run.resume, hub);
}

int run_actor_rank(const MpiSession& session) {
  std::string startup;
  session.broadcast(startup);
  if (startup.empty()) return 2;  // rank 0 says why
  ByteReader<MessageError> r(startup, "rank 0's startup", "message");
  const std::int64_t start = r.counter("start env steps");
  const ExperimentConfig config = load_experiment_text(r.bytes(), "the experiment of rank 0");
  ActorRank rank(config, session, start);
  return rank.run();
}

}  // namespace

bool built_with_mpi() { return true; }

RankOutcome train_distributed(const ExperimentConfig& deciding, const std::function<DistributedRun()>& prepare) {
  MpiSession session;
  if (session.size() < 2)
    throw ConfigError({deciding.diagnostic("runner.distributed",
                                           "\"mpi\" needs 2 or more ranks (rank 0 learns, the others act); this job has " +
                                               std::to_string(session.size()) + ": mpirun -n 3 ho2 train CONFIG")});
  if (session.rank() == 0) return {0, run_learner_rank(session, prepare), 0};
  return {session.rank(), std::nullopt, run_actor_rank(session)};
}

}  // namespace ho2
