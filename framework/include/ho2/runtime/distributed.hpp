#pragma once
// Distributed training (runner.distributed = "mpi"; docs/distributed.md):
//   mpirun -n N ho2 train CONFIG
// Rank 0 runs the learner, the replay, evaluation, metrics, plots and checkpoints;
// ranks 1..N-1 each run runner.actors actor threads and send the learner finished
// episodes (ho2/runtime/actor_messages.hpp), pulling its newest parameters.
#include <filesystem>
#include <functional>
#include <optional>

#include "ho2/experiment_config.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/trainer.hpp"

namespace ho2 {

// True when this build has the MPI transport (CMake option HO2_MPI).
bool built_with_mpi();

// The number of ranks a launcher started this process among, from its environment
// (Open MPI's mpirun, MPICH's Hydra, srun --mpi=pmi2); 1 when none did or it cannot tell.
int launched_ranks();

// What rank 0 trains: the experiment, its run folder and, with --resume, the state.
struct DistributedRun {
  ExperimentConfig config;
  std::filesystem::path run_dir;
  std::optional<CheckpointState> resume;
};

// The outcome of one rank: rank 0's summary; an actor rank's exit status
// (kOk, kFailure when its actors failed, kUsageError when rank 0 could not start).
struct RankOutcome {
  int rank = 0;
  std::optional<TrainSummary> summary;
  int exit_code = 0;
};

// Joins the MPI job and plays this rank's part. Rank 0 calls `prepare` (reading the
// experiment or checkpoint), then sends the actor ranks its resolved experiment and
// starting env step; the actor ranks use those, not their own files. `deciding` is
// the experiment every rank read to know it runs distributed (its diagnostics place
// errors). Throws ConfigError for a job of fewer than 2 ranks or a build without
// MPI; rank 0 rethrows what `prepare` or the run throws.
RankOutcome train_distributed(const ExperimentConfig& deciding, const std::function<DistributedRun()>& prepare);

}  // namespace ho2
