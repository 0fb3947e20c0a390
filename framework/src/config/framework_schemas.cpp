// The settings of the framework's own sections, [experiment], [runner] and [transfer].
#include <limits>

#include "ho2/experiment_config.hpp"

namespace ho2 {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr SettingSpec kExperiment[] = {
    {"name", SettingType::String, nullptr, 0, 0, "experiment name; the run folder is <output>/<name>-<timestamp>", nullptr},
    {"seed", SettingType::Int, "0", 0, 9.0e18, "experiment seed; actor, episode and network seeds derive from it", nullptr},
    {"output", SettingType::String, "\"runs\"", 0, 0, "folder that run folders are created in", nullptr},
};

constexpr SettingSpec kRunner[] = {
    {"mode", SettingType::String, "\"async\"", 0, 0,
     "async: actor threads and a learner thread (fast); sync: one thread interleaved, bit-reproducible", "async|sync"},
    {"actors", SettingType::Int, "1", 1, 256,
     "actor threads, each with its own simulator (distributed: on every actor rank)", nullptr},
    {"distributed", SettingType::String, "\"none\"", 0, 0,
     "none: one process; mpi: launched by mpirun/srun, rank 0 learns, the other ranks run the actors "
     "(docs/distributed.md)",
     "none|mpi"},
    {"evaluate_on", SettingType::String, "\"learner\"", 0, 0,
     "learner: evaluations run on the learner's process (rank 0); actor_rank: on actor rank 1 of a distributed run, "
     "beside its actors (the final evaluation stays on rank 0)",
     "learner|actor_rank"},
    {"env_steps", SettingType::Int, "100000", 1, 1e12, "environment steps to train for", nullptr},
    {"learner_steps_per_env_step", SettingType::Float, "0.125", 0, 1000,
     "learner steps per environment step (the replay ratio)", nullptr},
    {"min_replay", SettingType::Int, "1000", 1, 1e9, "transitions in replay before learning starts", nullptr},
    {"replay_capacity", SettingType::Int, "2000000", 1, 1e9, "replay capacity in transitions (HO2 paper, Table 3: 2e6)", nullptr},
    {"segment_length", SettingType::Int, "8", 1, 1000, "steps per replayed segment (HO2 paper, Table 3: 8)", nullptr},
    {"batch_size", SettingType::Int, "256", 1, 1e6, "segments per learner step (HO2 paper, Table 3: 256)", nullptr},
    {"policy_refresh", SettingType::Int, "100", 1, 1e9, "actor steps between copies of the learner's policy", nullptr},
    {"normalize_observations", SettingType::Bool, "false", 0, 0,
     "normalise every observation dimension by its running mean and standard deviation over the actors' observations",
     nullptr},
    {"observation_clip", SettingType::Float, "5", 1e-3, 1e6,
     "normalised observations are clipped to +-this (normalize_observations)", nullptr},
    {"task_schedule", SettingType::String, "\"uniform\"", 0, 0,
     "how an actor picks the task of an episode: uniform over tasks, or round_robin", "uniform|round_robin"},
    {"eval_every", SettingType::Int, "10000", 1, 1e12, "environment steps between evaluations", nullptr},
    {"eval_episodes", SettingType::Int, "10", 1, 1e6, "evaluation episodes per task", nullptr},
    {"eval_action", SettingType::String, "\"mean\"", 0, 0, "action used in evaluation", "mean|sample"},
    {"checkpoint_every", SettingType::Int, "50000", 1, 1e12, "environment steps between checkpoints", nullptr},
    {"checkpoint_replay", SettingType::Bool, "false", 0, 0, "store the replay in checkpoints (exact resume in async mode)",
     nullptr},
    {"learner_threads", SettingType::Int, "2", 1, 256, "threads for the learner's matrix products", nullptr},
    {"log_every", SettingType::Int, "1000", 1, 1e12, "environment steps between metrics rows", nullptr},
    {"time_limit_s", SettingType::Float, "0", 0, kInf, "stop after this many seconds of wall time (0: no limit)", nullptr},
    {"step_timeout_s", SettingType::Float, "600", 0, 1e6,
     "seconds an actor, learner or evaluation step may take before the run ends as hung (0: no watchdog)", nullptr},
    {"tasks", SettingType::StringList, "[]", 0, 0,
     "the simulator's tasks this run trains and evaluates on, by name (empty: all); the rest are hidden", "@tasks"},
};

// Sequential transfer (HO2 paper, appendix B.3): a new run starts from an earlier run's parameters.
constexpr SettingSpec kTransfer[] = {
    {"from", SettingType::String, "\"\"", 0, 0,
     "run folder (its newest checkpoint) or checkpoint file to take parameters from; empty: no transfer", nullptr},
    {"reuse", SettingType::StringList, "[\"options\"]", 0, 0,
     "policy parts whose parameters are taken: options (with the options' torso), controller, terminations",
     "options|controller|terminations"},
    {"fine_tune", SettingType::Bool, "true", 0, 0,
     "keep training the taken parameters; false freezes them (the optimizer never changes them)", nullptr},
};

}  // namespace

const SettingSchema& experiment_schema() {
  static const SettingSchema schema = make_schema(kExperiment, std::size(kExperiment));
  return schema;
}

const SettingSchema& runner_schema() {
  static const SettingSchema schema = make_schema(kRunner, std::size(kRunner));
  return schema;
}

const SettingSchema& transfer_schema() {
  static const SettingSchema schema = make_schema(kTransfer, std::size(kTransfer));
  return schema;
}

}  // namespace ho2
