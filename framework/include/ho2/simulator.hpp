#pragma once
// The Simulator interface: a Gymnasium-style `reset(seed)` / `step` contract over
// flat float buffers, so stepping never allocates.
//
// Contract (checked by the Simulator conformance suite):
// - `reset(seed, task)` is deterministic: the same seed, task and actions give
//   bit-identical observations and rewards on one machine.
// - `step` clips actions into [action_low, action_high]; a wrong-sized action is an
//   error (std::invalid_argument).
// - Observations and rewards are always finite. A physics blow-up (NaN, instability,
//   exploding velocities) ends the episode with `truncated = blew_up = true`.
// - `terminated` (task failure or success) and `truncated` (time limit, blow-up) are
//   kept apart; after either, the next call must be `reset`.
#include <cstdint>
#include <span>

#include "ho2/env_spec.hpp"

namespace ho2 {

struct StepResult {
  bool terminated = false;  // the MDP ended: do not bootstrap
  bool truncated = false;   // cut short (time limit, blow-up): bootstrap
  bool blew_up = false;     // physics became invalid; implies truncated
  bool success = false;     // the active task is solved at this step
};

class Simulator {
 public:
  virtual ~Simulator() = default;

  // Fixed for the lifetime of the instance.
  virtual const EnvSpec& spec() const = 0;

  // Starts an episode of task `task` (0 <= task < spec().num_tasks()) and writes the
  // first observation (spec().observation_size floats).
  virtual void reset(std::uint64_t seed, int task, std::span<float> observation) = 0;

  // Advances one control step. Writes the next observation and the reward of every
  // task (spec().num_tasks() floats), whichever task is active.
  virtual StepResult step(std::span<const float> action, std::span<float> observation,
                          std::span<float> rewards) = 0;
};

}  // namespace ho2
