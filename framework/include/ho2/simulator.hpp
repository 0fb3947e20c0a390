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
// - Camera images (spec().images) come from `observe_images` after reset and step,
//   as bytes, never converted to float on the way to the replay.
// - `terminated` (task failure or success) and `truncated` (time limit, blow-up) are
//   kept apart; after either, the next call must be `reset`.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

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

  // Writes the camera images of the observation that the last reset() or step()
  // wrote: spec().image_bytes bytes, the groups of spec().images in order, uint8.
  // Called after every reset() and step() when spec().images is not empty;
  // throws std::invalid_argument for a buffer of another size.
  virtual void observe_images(std::span<std::uint8_t> pixels) {
    if (!pixels.empty() || !spec().images.empty())
      throw std::logic_error("this simulator declares camera images but does not implement observe_images");
  }

  // Views a person can watch a policy from (`ho2 video`): the camera names render()
  // accepts, first the default one. Empty (the default) for a simulator that cannot
  // render.
  virtual std::vector<std::string> cameras() const { return {}; }
  // Renders the current state from `camera` into `rgb`: height x width x 3 bytes,
  // the top image row first. Throws std::invalid_argument for a camera not in
  // cameras() or a buffer of another size, std::runtime_error when rendering is not
  // available on this machine (the message says what is missing).
  virtual void render(const std::string& camera, int width, int height, std::span<std::uint8_t> rgb) {
    (void)width, (void)height, (void)rgb;
    throw std::invalid_argument("this simulator has no camera '" + camera + "': it cannot render");
  }
};

}  // namespace ho2
