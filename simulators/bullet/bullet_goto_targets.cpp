#include "bullet_goto_targets.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ant_body.hpp"
#include "ball_body.hpp"
#include "ho2/rng.hpp"
#include "ho2/sim/action.hpp"

namespace ho2 {
namespace {

constexpr float kActionBound = 1.0f;  // every motor takes [-1, 1] (torque = gear * action)

BulletBodyKind body_kind(const std::string& name) {
  if (name == "ball") return BulletBodyKind::Ball;
  if (name == "ant") return BulletBodyKind::Ant;
  throw std::invalid_argument("bullet goto_targets: unknown body '" + name + "' (ball, ant)");
}

int proprio_size(BulletBodyKind kind) {
  return kind == BulletBodyKind::Ball ? BulletBall::kProprioSize : BulletAnt::kProprioSize;
}

int action_size(BulletBodyKind kind) {
  return kind == BulletBodyKind::Ball ? BulletBall::kActionSize : BulletAnt::kActionSize;
}

void validate(const BulletGotoTargetsConfig& c) {
  validate_goto_targets_settings(c.geometry);
  if (c.max_episode_steps < 1) throw std::invalid_argument("bullet: max_episode_steps must be at least 1");
  if (!(c.scene.physics_dt > 0.0)) throw std::invalid_argument("bullet: physics_dt must be positive");
  if (c.scene.substeps < 1) throw std::invalid_argument("bullet: substeps must be at least 1");
}

// Heading of the torso: the yaw of its x axis in the floor plane (the MuJoCo
// plugin's atan2 of the torso site's x axis).
double heading(const btQuaternion& orientation) {
  const btVector3 x = quatRotate(orientation, btVector3(1, 0, 0));
  return std::atan2(x.y(), x.x());
}

}  // namespace

BulletGotoTargetsConfig bullet_goto_targets_config_from(const Settings& settings) {
  const std::string& task = settings.get_string("task");
  if (task != "goto_targets") throw std::invalid_argument("bullet: unknown task '" + task + "'");
  BulletGotoTargetsConfig c;
  c.geometry = goto_targets_settings_from(settings);
  c.scene.body = body_kind(settings.get_string("body"));
  c.scene.physics_dt = settings.get_float("physics_dt");
  c.scene.substeps = static_cast<int>(settings.get_int("substeps"));
  c.max_episode_steps = static_cast<int>(settings.get_int("max_episode_steps"));
  return c;
}

BulletGotoTargets::BulletGotoTargets(const Settings& settings)
    : BulletGotoTargets(bullet_goto_targets_config_from(settings)) {}

BulletGotoTargets::BulletGotoTargets(const BulletGotoTargetsConfig& config) : config_(config) {
  validate(config_);
  config_.scene.room_half_size = config_.geometry.room_half_size;  // one room, one size
  proprio_size_ = proprio_size(config_.scene.body);
  set_goto_targets_layout(spec_, proprio_size_);
  spec_.action_size = action_size(config_.scene.body);
  spec_.action_low.assign(spec_.action_size, -kActionBound);
  spec_.action_high.assign(spec_.action_size, kActionBound);
  spec_.max_episode_steps = config_.max_episode_steps;
  spec_.control_dt = config_.scene.physics_dt * config_.scene.substeps;
  last_observation_.assign(spec_.observation_size, 0.0f);
}

void BulletGotoTargets::reset(std::uint64_t seed, int task, std::span<float> observation) {
  require_size(observation, static_cast<std::size_t>(spec_.observation_size), "observation");
  if (task < 0 || task >= spec_.num_tasks())
    throw std::invalid_argument("bullet: task " + std::to_string(task) + " is not in [0, " +
                                std::to_string(spec_.num_tasks()) + ")");
  Rng rng(seed);
  layout_ = sample_goto_targets_layout(config_.geometry, rng);
  scene_.reset();  // the old world goes before the new one is built
  scene_.emplace(config_.scene, BulletSpawn{layout_.spawn.x, layout_.spawn.y, layout_.spawn_yaw});
  task_ = task;
  steps_ = 0;
  running_ = true;
  write_observation(observation);
  std::copy(observation.begin(), observation.end(), last_observation_.begin());
}

StepResult BulletGotoTargets::step(std::span<const float> action, std::span<float> observation,
                                   std::span<float> rewards) {
  const auto clipped = std::span(clipped_).first(spec_.action_size);
  clip_action(action, spec_.action_low, spec_.action_high, clipped);
  require_size(observation, static_cast<std::size_t>(spec_.observation_size), "observation");
  require_size(rewards, static_cast<std::size_t>(spec_.num_tasks()), "rewards");
  if (!running_) throw std::logic_error("bullet: step() without a running episode; call reset() first");

  ++steps_;
  if (!scene_->step(clipped)) {
    running_ = false;
    std::copy(last_observation_.begin(), last_observation_.end(), observation.begin());
    return blown_up_step(observation, rewards);
  }
  write_observation(observation);
  if (!all_finite(observation)) {
    running_ = false;
    std::copy(last_observation_.begin(), last_observation_.end(), observation.begin());
    return blown_up_step(observation, rewards);
  }
  std::copy(observation.begin(), observation.end(), last_observation_.begin());

  const BulletBody& body = scene_->body();
  const auto points = std::span(reach_points_).first(body.reach_point_count());
  body.write_reach_points(points);
  StepResult result;
  // Reaching the target pays every step and never ends the episode (ho2/tasks/goto_targets.hpp).
  result.success = write_goto_rewards(layout_, config_.geometry.target_half_size, points, task_, rewards);
  result.truncated = steps_ >= config_.max_episode_steps;
  running_ = !result.truncated;
  return result;
}

void BulletGotoTargets::write_observation(std::span<float> observation) const {
  const BulletBody& body = scene_->body();
  body.write_proprio(scene_->sensors(), observation.first(proprio_size_));
  const TorsoKinematics torso = body.torso();
  write_egocentric_targets(layout_, {torso.position.x(), torso.position.y(), torso.position.z()},
                           heading(torso.orientation), observation.subspan(proprio_size_, kGotoTargetsObsSize));
  write_task_one_hot(task_, observation.subspan(proprio_size_ + kGotoTargetsObsSize, kGotoTaskObsSize));
}

}  // namespace ho2
