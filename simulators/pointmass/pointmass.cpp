#include "pointmass.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "ho2/rng.hpp"
#include "ho2/sim/action.hpp"

namespace ho2 {
namespace {

constexpr std::array<float, kPointMassActionSize> kActionLow = {-1.0f, -1.0f};
constexpr std::array<float, kPointMassActionSize> kActionHigh = {1.0f, 1.0f};

void validate(const PointMassConfig& c) {
  validate_goto_targets_settings(c.geometry);
  if (c.max_episode_steps < 1) throw std::invalid_argument("pointmass: max_episode_steps must be at least 1");
  if (!(c.control_dt > 0.0)) throw std::invalid_argument("pointmass: control_dt must be positive");
  if (!(c.max_accel > 0.0)) throw std::invalid_argument("pointmass: max_accel must be positive");
  if (!(c.damping > 0.0)) throw std::invalid_argument("pointmass: damping must be positive");
}

}  // namespace

PointMassConfig pointmass_config_from(const Settings& settings) {
  const std::string& task = settings.get_string("task");
  if (task != "goto_targets") throw std::invalid_argument("pointmass: unknown task '" + task + "'");
  PointMassConfig c;
  c.geometry = goto_targets_settings_from(settings);
  c.max_episode_steps = static_cast<int>(settings.get_int("max_episode_steps"));
  c.control_dt = settings.get_float("control_dt");
  c.max_accel = settings.get_float("max_accel");
  c.damping = settings.get_float("damping");
  return c;
}

PointMass::PointMass(const Settings& settings) : PointMass(pointmass_config_from(settings)) {}

PointMass::PointMass(const PointMassConfig& config) : config_(config) {
  validate(config_);
  set_goto_targets_layout(spec_, kPointMassProprioSize);
  spec_.action_size = kPointMassActionSize;
  spec_.action_low.assign(kActionLow.begin(), kActionLow.end());
  spec_.action_high.assign(kActionHigh.begin(), kActionHigh.end());
  spec_.max_episode_steps = config_.max_episode_steps;
  spec_.control_dt = config_.control_dt;
  decay_ = std::exp(-config_.damping * config_.control_dt);
}

void PointMass::reset(std::uint64_t seed, int task, std::span<float> observation) {
  require_size(observation, static_cast<std::size_t>(spec_.observation_size), "observation");
  if (task < 0 || task >= spec_.num_tasks())
    throw std::invalid_argument("pointmass: task " + std::to_string(task) + " is not in [0, " +
                                std::to_string(spec_.num_tasks()) + ")");
  Rng rng(seed);
  layout_ = sample_goto_targets_layout(config_.geometry, rng);
  position_ = {layout_.spawn.x, layout_.spawn.y};
  velocity_ = {0.0, 0.0};
  yaw_ = layout_.spawn_yaw;
  task_ = task;
  steps_ = 0;
  running_ = true;
  write_observation(observation);
}

StepResult PointMass::step(std::span<const float> action, std::span<float> observation,
                           std::span<float> rewards) {
  std::array<float, kPointMassActionSize> a{};
  clip_action(action, kActionLow, kActionHigh, a);
  require_size(observation, static_cast<std::size_t>(spec_.observation_size), "observation");
  require_size(rewards, static_cast<std::size_t>(spec_.num_tasks()), "rewards");
  if (!running_) throw std::logic_error("pointmass: step() without a running episode; call reset() first");

  const double c = std::cos(yaw_);
  const double s = std::sin(yaw_);
  const double dt = config_.control_dt;
  const double k = config_.damping;
  // Terminal velocity of the commanded force, rotated from the heading frame.
  const double gain = config_.max_accel / k;
  const std::array<double, 2> terminal = {gain * (c * a[0] - s * a[1]), gain * (s * a[0] + c * a[1])};
  // Exact solution of dv/dt = k (u - v): v(dt) = u + (v0 - u) e^{-k dt},
  // x(dt) = x0 + u dt + (v0 - u) (1 - e^{-k dt}) / k.
  const double h = config_.geometry.room_half_size;
  for (int i = 0; i < 2; ++i) {
    const double excess = velocity_[i] - terminal[i];
    position_[i] += terminal[i] * dt + excess * (1.0 - decay_) / k;
    velocity_[i] = terminal[i] + excess * decay_;
    if (std::abs(position_[i]) >= h) {  // inelastic wall
      position_[i] = std::copysign(h, position_[i]);
      velocity_[i] = 0.0;
    }
  }
  ++steps_;

  const PlanarPoint body{position_[0], position_[1]};
  StepResult result;
  // Reaching the target pays every step and never ends the episode (ho2/tasks/goto_targets.hpp).
  result.success = write_goto_rewards(layout_, config_.geometry.target_half_size, std::span(&body, 1), task_, rewards);
  result.truncated = steps_ >= config_.max_episode_steps;
  running_ = !result.truncated;
  write_observation(observation);
  return result;
}

void PointMass::write_observation(std::span<float> observation) const {
  const double c = std::cos(yaw_);
  const double s = std::sin(yaw_);
  observation[0] = static_cast<float>(c * velocity_[0] + s * velocity_[1]);   // forward
  observation[1] = static_cast<float>(-s * velocity_[0] + c * velocity_[1]);  // left
  observation[2] = static_cast<float>(c);
  observation[3] = static_cast<float>(s);
  write_egocentric_targets(layout_, {position_[0], position_[1], 0.0}, yaw_,
                           observation.subspan(kPointMassProprioSize, kGotoTargetsObsSize));
  write_task_one_hot(task_, observation.subspan(kPointMassProprioSize + kGotoTargetsObsSize, kGotoTaskObsSize));
}

}  // namespace ho2
