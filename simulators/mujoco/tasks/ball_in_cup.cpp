#include "ball_in_cup.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ball_in_cup_task.hpp"

namespace ho2::mujoco {
namespace {

constexpr const char* kActuatedJointNames[kBallInCupActuated] = {"j1", "j2", "j6", "j7"};
// Home pose of the actuated joints: arm straight out along +x, wrist turned so the
// cup opens upwards.
constexpr std::array<double, kBallInCupActuated> kHomePose = {0.0, 0.0, -std::numbers::pi / 2, 0.0};
// Each episode starts from the home pose plus uniform noise in [-h, h] (rad) on the
// actuated joints, with the ball hanging at rest on the taut string.
constexpr double kHomeNoise = 0.05;
constexpr int kFrameSkip = 25;  // 25 x 2 ms: Table 7's 20 Hz control
constexpr int kEpisodeSteps = 600;  // HO2 paper, B.2: "Episode lengths are up to 600 steps"
constexpr double kSuccessReward = 0.95;

int require_id(const mjModel& m, mjtObj type, const char* name) {
  const int id = mj_name2id(&m, type, name);
  if (id < 0) throw std::runtime_error(std::string("mujoco: ball_in_cup model has no '") + name + "'");
  return id;
}

}  // namespace

BallInCupTask::BallInCupTask(const Settings& settings)
    : MujocoTask(settings,
                 {.model_file = "ball_in_cup.xml", .frame_skip = kFrameSkip, .max_episode_steps = kEpisodeSteps}) {
  const mjModel& m = model();
  for (int k = 0; k < kBallInCupActuated; ++k) {
    const int joint = require_id(m, mjOBJ_JOINT, kActuatedJointNames[k]);
    qpos_adr_[k] = m.jnt_qposadr[joint];
    dof_adr_[k] = m.jnt_dofadr[joint];
    if (m.actuator_trnid[2 * k] != joint)
      throw std::runtime_error("mujoco: ball_in_cup actuator order must be j1, j2, j6, j7");
  }
  const int ball_joint = require_id(m, mjOBJ_JOINT, "ball_free");
  ball_qpos_adr_ = m.jnt_qposadr[ball_joint];
  ball_dof_adr_ = m.jnt_dofadr[ball_joint];
  cup_site_ = require_id(m, mjOBJ_SITE, "cup_frame");
  ball_site_ = require_id(m, mjOBJ_SITE, "ball_center");
  bearing_site_ = require_id(m, mjOBJ_SITE, "bearing");
  if (m.nu != kBallInCupActuated) throw std::runtime_error("mujoco: ball_in_cup model must have 4 actuators");

  EnvSpec spec;
  spec.groups = {{"joint_pos", 0, kBallInCupArmJoints},
                 {"joint_vel", kBallInCupArmJoints, kBallInCupArmJoints},
                 {"tcp_pose", 2 * kBallInCupArmJoints, 7},
                 {"last_command", 2 * kBallInCupArmJoints + 7, kBallInCupArmJoints}};
  spec.observation_size = 3 * kBallInCupArmJoints + 7;
  spec.action_size = kBallInCupActuated;  // bounds: the actuators' ctrlrange, [-2, 2] rad/s
  spec.task_names.assign(kBallInCupTaskNames.begin(), kBallInCupTaskNames.end());
  set_spec(std::move(spec));
}

void BallInCupTask::start_episode(Rng& rng) {
  const mjModel& m = model();
  mjData& d = mutable_data();
  for (int k = 0; k < kBallInCupActuated; ++k)
    d.qpos[qpos_adr_[k]] = kHomePose[k] + kHomeNoise * (2.0 * rng.uniform() - 1.0);
  last_command_.fill(0.0f);
  // The ball hangs straight below the bearing, the string just taut.
  mj_kinematics(&m, &d);
  const mjtNum* bearing = d.site_xpos + 3 * bearing_site_;
  mjtNum* ball = d.qpos + ball_qpos_adr_;
  ball[0] = bearing[0];
  ball[1] = bearing[1];
  ball[2] = bearing[2] - kStringLength;
  ball[3] = 1.0;
  ball[4] = ball[5] = ball[6] = 0.0;
}

void BallInCupTask::place_ball(const CupFramePoint& b) {
  const mjModel& m = model();
  mjData& d = mutable_data();
  mjtNum world[3];
  mju_mulMatVec(world, d.site_xmat + 9 * cup_site_, b.data(), 3, 3);
  mjtNum* ball = d.qpos + ball_qpos_adr_;
  for (int i = 0; i < 3; ++i) ball[i] = d.site_xpos[3 * cup_site_ + i] + world[i];
  std::fill_n(d.qvel + ball_dof_adr_, 6, 0.0);
  mj_forward(&m, &d);
}

CupFramePoint BallInCupTask::ball_in_cup_frame() const {
  const mjData& d = data();
  mjtNum offset[3];
  mju_sub3(offset, d.site_xpos + 3 * ball_site_, d.site_xpos + 3 * cup_site_);
  CupFramePoint b{};
  mju_mulMatTVec(b.data(), d.site_xmat + 9 * cup_site_, offset, 3, 3);
  return b;
}

void BallInCupTask::write_action(std::span<const float> clipped) {
  mjData& d = mutable_data();
  for (int k = 0; k < kBallInCupActuated; ++k) {
    d.ctrl[k] = clipped[k];
    last_command_[kBallInCupActuatedSlots[k]] = clipped[k];
    // The robot's own controller cancels gravity and Coriolis torques of the arm
    // (qfrc_bias of the current state, held for the control step), so the velocity
    // servos only track the command and a zero command holds the arm still.
    d.qfrc_applied[dof_adr_[k]] = d.qfrc_bias[dof_adr_[k]];
  }
}

void BallInCupTask::write_observation(std::span<float> observation) const {
  const mjData& d = data();
  std::fill(observation.begin(), observation.end(), 0.0f);
  for (int k = 0; k < kBallInCupActuated; ++k) {
    const int slot = kBallInCupActuatedSlots[k];
    observation[slot] = static_cast<float>(d.qpos[qpos_adr_[k]]);
    observation[kBallInCupArmJoints + slot] = static_cast<float>(d.qvel[dof_adr_[k]]);
  }
  float* tcp = observation.data() + 2 * kBallInCupArmJoints;
  mjtNum quat[4];
  mju_mat2Quat(quat, d.site_xmat + 9 * cup_site_);
  const mjtNum sign = quat[0] < 0.0 ? -1.0 : 1.0;  // q and -q are the same rotation
  for (int i = 0; i < 3; ++i) tcp[i] = static_cast<float>(d.site_xpos[3 * cup_site_ + i]);
  for (int i = 0; i < 4; ++i) tcp[3 + i] = static_cast<float>(sign * quat[i]);
  std::copy(last_command_.begin(), last_command_.end(), tcp + 7);
}

TaskOutcome BallInCupTask::evaluate(std::span<float> rewards) const {
  ball_in_cup_rewards(ball_in_cup_frame(), rewards.first<kNumBallInCupTasks>());
  return {.terminated = false, .success = rewards[active_task()] >= kSuccessReward};
}

std::unique_ptr<Simulator> make_ball_in_cup(const Settings& settings) {
  return std::make_unique<BallInCupTask>(settings);
}

}  // namespace ho2::mujoco
