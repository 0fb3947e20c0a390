#include "template_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ho2/rng.hpp"

namespace ho2 {

namespace {

void require_size(std::size_t got, int want, const char* what) {
  if (got != static_cast<std::size_t>(want))
    throw std::invalid_argument(std::string("template_simulator: ") + what + " has " + std::to_string(got) +
                                " entries, expected " + std::to_string(want));
}

}  // namespace

TemplateSimulator::TemplateSimulator(const Settings& settings)
    : max_accel_(settings.get_float("max_accel")),
      damping_(settings.get_float("damping")),
      half_length_(settings.get_float("half_length")),
      tolerance_(settings.get_float("tolerance")) {
  // The spec is built once; runners size their buffers from it.
  spec_.groups = {{"proprio", 0, 2}};  // [x, v]
  spec_.observation_size = 2;
  spec_.action_size = 1;
  spec_.action_low = {-1.0f};
  spec_.action_high = {1.0f};
  spec_.task_names = {"reach_origin"};
  spec_.max_episode_steps = static_cast<int>(settings.get_int("max_episode_steps"));
  spec_.control_dt = settings.get_float("control_dt");
  decay_ = std::exp(-damping_ * spec_.control_dt);
}

void TemplateSimulator::reset(std::uint64_t seed, int task, std::span<float> observation) {
  if (task < 0 || task >= spec_.num_tasks())
    throw std::invalid_argument("template_simulator: task " + std::to_string(task) + " out of range");
  require_size(observation.size(), spec_.observation_size, "the observation");
  // Everything random comes from ho2::Rng seeded here: the same seed gives the same
  // episode bit for bit. Starts lie at least 2 * tolerance away from the origin.
  Rng rng(seed);
  const double lo = std::min(2.0 * tolerance_, half_length_);
  const double magnitude = lo + (half_length_ - lo) * rng.uniform();
  x_ = rng.uniform() < 0.5 ? -magnitude : magnitude;
  v_ = 0.0;
  steps_ = 0;
  write_observation(observation);
}

StepResult TemplateSimulator::step(std::span<const float> action, std::span<float> observation,
                                   std::span<float> rewards) {
  require_size(action.size(), spec_.action_size, "the action");
  require_size(observation.size(), spec_.observation_size, "the observation");
  require_size(rewards.size(), spec_.num_tasks(), "the reward vector");
  // Out-of-bounds actions are clipped, never rejected.
  const double a = std::clamp(static_cast<double>(action[0]), double{spec_.action_low[0]},
                              double{spec_.action_high[0]});

  // Exact solution of dv/dt = accel - damping * v over one step of length dt.
  const double terminal = max_accel_ * a / damping_;  // the speed the drag settles at
  const double dt = spec_.control_dt;
  const double v_next = terminal + (v_ - terminal) * decay_;
  x_ += terminal * dt + (v_ - terminal) * (1.0 - decay_) / damping_;
  v_ = v_next;
  if (std::abs(x_) >= half_length_) {  // the wall stops the point
    x_ = std::copysign(half_length_, x_);
    v_ = 0.0;
  }
  ++steps_;

  write_observation(observation);
  rewards[0] = static_cast<float>(-std::abs(x_) / half_length_);
  StepResult result;
  result.success = std::abs(x_) < tolerance_ && std::abs(v_) < tolerance_;
  // terminated (the task is solved: do not bootstrap) and truncated (time limit:
  // bootstrap) are kept apart; success wins when both happen on the same step.
  result.terminated = result.success;
  result.truncated = !result.terminated && steps_ >= spec_.max_episode_steps;
  return result;
}

void TemplateSimulator::write_observation(std::span<float> observation) const {
  observation[0] = static_cast<float>(x_);
  observation[1] = static_cast<float>(v_);
}

}  // namespace ho2
