#pragma once
// Checkpoints: everything a resumed run needs, in one file written atomically.
//
// Layout: magic "HO2CKPT" + NUL, u32 format version, u64 payload size, payload,
// u64 FNV-1a hash of the payload. The hash is checked before anything is parsed,
// so a truncated or corrupt file is rejected whole (CheckpointError) and never
// half-loaded. A checkpoint is untrusted input all the same: every count is checked
// against the bytes left before anything is allocated for it, counters against
// bounds no run reaches; the blobs (policies, optimizer, replay) are checked by
// their own readers against the experiment they are loaded into.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ho2/env_spec.hpp"
#include "ho2/runtime/actor.hpp"
#include "ho2/runtime/evaluator.hpp"

namespace ho2 {

inline constexpr std::uint32_t kCheckpointVersion = 2;

struct CheckpointState {
  std::string config_toml;  // the resolved experiment the run was started with
  std::int64_t env_steps = 0;
  std::int64_t learner_steps = 0;
  std::int64_t episodes = 0;
  std::int64_t learn_start = -1;  // env step at which learning began (-1: not yet)
  std::int64_t blowups = 0;
  double wall_s = 0;
  std::array<std::uint64_t, 4> learner_rng{};
  std::vector<std::array<std::uint64_t, 4>> actor_rngs;
  std::vector<std::int64_t> actor_episodes;
  std::string policy;         // parameter archive of the online policy
  std::string target_policy;  // parameter archive of the target policy
  std::string optimizer;  // Optimizer::save
  std::string replay;     // ReplayBuffer::save, or empty
  // ObservationMoments::save of the running observation statistics and of those the
  // saved policy was trained with; empty without runner.normalize_observations.
  std::string observation_moments;
  std::string policy_observation_moments;
  std::vector<EvalResult> evaluations;
  // The metrics row in progress, so a resumed run writes the same rows.
  ActorStats row_stats;
  std::vector<std::pair<std::string, double>> metric_sums;
  std::int64_t metric_count = 0;
  bool pending_eval = false;
};

void write_checkpoint(const std::filesystem::path& file, const CheckpointState& state);
CheckpointState read_checkpoint(const std::filesystem::path& file);
// The file's bytes, and back; `name` names the checkpoint in messages.
std::string serialize_checkpoint(const CheckpointState& state);
// The file around a payload: magic, version, size, then the payload and its checksum
// (what serialize_checkpoint wraps its payload in; tests seal mutated payloads).
std::string seal_checkpoint_payload(std::string_view payload);
CheckpointState parse_checkpoint(std::string_view data, const std::string& name);
// What of a parsed checkpoint only the experiment can check: one evaluation entry
// per task of `env` (CheckpointError otherwise). The actor count and the blobs are
// checked where they are restored.
void check_checkpoint_fits(const CheckpointState& state, const EnvSpec& env);

// "<run>/checkpoints/ckpt-<env_steps 12 digits>.ho2ckpt"
std::filesystem::path checkpoint_path(const std::filesystem::path& run_dir, std::int64_t env_steps);
// The newest checkpoint of a run folder (or the file itself when given a file).
std::optional<std::filesystem::path> latest_checkpoint(const std::filesystem::path& run_or_file);

}  // namespace ho2
