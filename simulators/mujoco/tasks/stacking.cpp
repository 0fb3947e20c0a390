#include "stacking.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "../model_lookup.hpp"
#include "../mujoco_task.hpp"
#include "stacking_layout.hpp"
#include "stacking_rewards.hpp"

namespace ho2::mujoco {
namespace {

// Table 5: Cartesian velocity (m/s), wrist rotation velocity (rad/s), finger speed (tics/s).
constexpr int kActionSize = 5;
constexpr float kMaxLinearSpeed = 0.07f;
constexpr float kMaxWristSpeed = 1.0f;
constexpr float kMaxFingerSpeed = 255.0f;
// The Robotiq convention: 0 tics fully open, 255 tics fully closed.
constexpr double kFingerTics = 255.0;
// Closing travel of each finger from fully open to fully closed (models/stacking.xml).
constexpr double kFingerTravel = 0.0415;
// Largest lead of the finger target over the fingers: 90 tics (14.6 mm) times the
// finger servos' kp (1500 N/m) exceeds their 20 N force limit, so a blocked finger
// still squeezes with the full grip force.
constexpr double kFingerWindup = 90.0;

// Virtual walls: the TCP stays in a box above the basket (HO2 paper, B.2). Its floor keeps
// the pads 1 mm above the basket floor; the wrist turns at most this far either way.
constexpr std::array<double, 3> kWallLow = {-0.10, -0.10, 0.023};
constexpr std::array<double, 3> kWallHigh = {0.10, 0.10, 0.25};
constexpr double kWristLimit = 3.0;

// One frame of Table 6 (without the arm's 7 joints: the gantry has 4).
constexpr int kGantryJoints = 4;
constexpr int kFrameSize = 3 * kGantryJoints  // joint position, velocity, torque
                           + 2                // hand position (tics), velocity (tics/s)
                           + 6                // wrist force-torque
                           + 1                // binary grasp sensor
                           + 7                // TCP position and quaternion
                           + kActionSize;     // last control command
// Table 6: the current frame and two previous ones.
constexpr int kHistory = 3;
constexpr int kProprioSize = kHistory * kFrameSize;

// Cubes, in the order of the `objects` group; the first two are G and Y of the rewards.
constexpr int kCubes = 3;
constexpr std::array<const char*, kCubes> kCubeNames = {"cube_green", "cube_yellow", "cube_red"};
constexpr int kGreen = 0;
constexpr int kYellow = 1;
constexpr double kCubeHalfEdge = 0.025;
constexpr int kObjectsSize = kCubes * 7;  // position and quaternion per cube

// 20 Hz control over 5 ms physics steps; episodes of up to 600 steps (B.2).
constexpr int kFrameSkip = 10;
constexpr int kEpisodeSteps = 600;

class StackingTask final : public MujocoTask {
 public:
  explicit StackingTask(const Settings& settings)
      : MujocoTask(settings,
                   {.model_file = "stacking.xml", .frame_skip = kFrameSkip, .max_episode_steps = kEpisodeSteps}) {
    const mjModel& m = model();
    constexpr std::array<const char*, kGantryJoints> joints = {"gantry_x", "gantry_y", "gantry_z", "wrist"};
    for (int i = 0; i < kGantryJoints; ++i) {
      const int j = require_id(m, mjOBJ_JOINT, joints[i]);
      gantry_qpos_[i] = m.jnt_qposadr[j];
      gantry_dof_[i] = m.jnt_dofadr[j];
      gantry_actuator_[i] = require_id(m, mjOBJ_ACTUATOR, joints[i]);
    }
    const int finger = require_id(m, mjOBJ_JOINT, "finger_left");
    finger_qpos_ = m.jnt_qposadr[finger];
    finger_dof_ = m.jnt_dofadr[finger];
    finger_actuators_ = {require_id(m, mjOBJ_ACTUATOR, "finger_left"),
                         require_id(m, mjOBJ_ACTUATOR, "finger_right")};
    pad_geoms_ = {require_id(m, mjOBJ_GEOM, "pad_left"), require_id(m, mjOBJ_GEOM, "pad_right")};
    for (int c = 0; c < kCubes; ++c) {
      cube_bodies_[c] = require_id(m, mjOBJ_BODY, kCubeNames[c]);
      cube_geoms_[c] = require_id(m, mjOBJ_GEOM, kCubeNames[c]);
      cube_qpos_[c] = m.jnt_qposadr[require_id(m, mjOBJ_JOINT, kCubeNames[c])];
    }
    tcp_site_ = require_id(m, mjOBJ_SITE, "tcp");
    force_adr_ = m.sensor_adr[require_id(m, mjOBJ_SENSOR, "wrist_force")];
    torque_adr_ = m.sensor_adr[require_id(m, mjOBJ_SENSOR, "wrist_torque")];
    // Gravity compensation of everything the gantry carries, as a robot's controller
    // does, so the z velocity servo tracks its command without sagging.
    gravity_compensation_ = m.body_subtreemass[require_id(m, mjOBJ_BODY, "carriage")] * -m.opt.gravity[2];

    EnvSpec spec;
    spec.groups = {{"proprio", 0, kProprioSize}, {"objects", kProprioSize, kObjectsSize}};
    spec.observation_size = kProprioSize + kObjectsSize;
    spec.action_size = kActionSize;
    spec.action_low = {-kMaxLinearSpeed, -kMaxLinearSpeed, -kMaxLinearSpeed, -kMaxWristSpeed, -kMaxFingerSpeed};
    spec.action_high = {kMaxLinearSpeed, kMaxLinearSpeed, kMaxLinearSpeed, kMaxWristSpeed, kMaxFingerSpeed};
    spec.task_names.assign(kStackingTaskNames.begin(), kStackingTaskNames.end());
    set_spec(std::move(spec));
  }

 protected:
  void start_episode(Rng& rng) override {
    mjData& d = mutable_data();
    std::array<CubePlacement, kCubes> cubes;
    place_cubes(rng, BasketLayout{}, cubes);
    for (int c = 0; c < kCubes; ++c) {
      mjtNum* q = d.qpos + cube_qpos_[c];
      q[0] = cubes[c].x;
      q[1] = cubes[c].y;
      q[2] = kCubeHalfEdge;
      q[3] = std::cos(0.5 * cubes[c].yaw);
      q[4] = 0.0;
      q[5] = 0.0;
      q[6] = std::sin(0.5 * cubes[c].yaw);
    }
    // The gripper starts open, pointing down, somewhere high above the basket.
    d.qpos[gantry_qpos_[0]] = 0.05 * (2.0 * rng.uniform() - 1.0);
    d.qpos[gantry_qpos_[1]] = 0.05 * (2.0 * rng.uniform() - 1.0);
    d.qpos[gantry_qpos_[2]] = 0.15 + 0.05 * rng.uniform();
    d.qpos[gantry_qpos_[3]] = 0.0;
    d.qfrc_applied[gantry_dof_[2]] = gravity_compensation_;
    finger_target_tics_ = 0.0;
    last_command_.fill(0.0f);
    history_filled_ = false;
  }

  void write_action(std::span<const float> clipped) override {
    // The frame the agent just saw becomes the newest history entry (Table 6).
    std::array<float, kFrameSize> seen;
    write_frame(seen);
    if (!history_filled_) previous_frames_.fill(seen);
    std::move_backward(previous_frames_.begin(), previous_frames_.end() - 1, previous_frames_.end());
    previous_frames_[0] = seen;
    history_filled_ = true;
    std::copy(clipped.begin(), clipped.end(), last_command_.begin());

    mjData& d = mutable_data();
    const double dt = control_dt();
    const mjtNum* tcp = d.site_xpos + 3 * tcp_site_;
    for (int i = 0; i < 3; ++i) {
      // Virtual walls: never command a motion that would leave the box within this
      // control step (and return into it when something pushed the TCP out).
      const double v = std::clamp<double>(clipped[i], (kWallLow[i] - tcp[i]) / dt, (kWallHigh[i] - tcp[i]) / dt);
      d.ctrl[gantry_actuator_[i]] = std::clamp<double>(v, -kMaxLinearSpeed, kMaxLinearSpeed);
    }
    const double wrist = d.qpos[gantry_qpos_[3]];
    const double w = std::clamp<double>(clipped[3], (-kWristLimit - wrist) / dt, (kWristLimit - wrist) / dt);
    d.ctrl[gantry_actuator_[3]] = std::clamp<double>(w, -kMaxWristSpeed, kMaxWristSpeed);
    // Finger speed integrates into the finger position target (tics). The target
    // stays within kFingerWindup of the fingers, so closing on a cube for long does
    // not leave a hidden backlog that delays opening.
    const double fingers = d.qpos[finger_qpos_] / kFingerTravel * kFingerTics;
    finger_target_tics_ = std::clamp(finger_target_tics_ + clipped[4] * dt, 0.0, kFingerTics);
    finger_target_tics_ = std::clamp(finger_target_tics_, fingers - kFingerWindup, fingers + kFingerWindup);
    for (int a : finger_actuators_) d.ctrl[a] = finger_target_tics_ / kFingerTics * kFingerTravel;
  }

  void write_observation(std::span<float> observation) const override {
    write_frame(observation.first<kFrameSize>());
    for (int h = 1; h < kHistory; ++h) {
      float* out = observation.data() + h * kFrameSize;
      if (history_filled_) std::copy(previous_frames_[h - 1].begin(), previous_frames_[h - 1].end(), out);
      else std::copy_n(observation.data(), kFrameSize, out);
    }
    const mjData& d = data();
    float* out = observation.data() + kProprioSize;
    for (int c = 0; c < kCubes; ++c) {
      const mjtNum* q = d.qpos + cube_qpos_[c];  // free joint: position, then quaternion
      for (int k = 0; k < 7; ++k) *out++ = static_cast<float>(q[k]);
    }
  }

  TaskOutcome evaluate(std::span<float> rewards) const override {
    const mjData& d = data();
    StackingScene scene;
    const mjtNum* tcp = d.site_xpos + 3 * tcp_site_;
    const mjtNum* green = d.xpos + 3 * cube_bodies_[kGreen];
    const mjtNum* yellow = d.xpos + 3 * cube_bodies_[kYellow];
    scene.tcp = {tcp[0], tcp[1], tcp[2]};
    scene.green = {green[0], green[1], green[2]};
    scene.yellow = {yellow[0], yellow[1], yellow[2]};
    scene.green_height_above_table = lowest_point(kGreen);
    scene.grasp = grasp_sensor();
    stacking_rewards(scene, rewards.first<kNumStackingTasks>());
    // Episodes run their full length (B.2); a task counts as solved while its reward
    // is at its maximum.
    return {.terminated = false, .success = rewards[active_task()] >= 1.0f};
  }

 private:
  // One Table 6 frame of the current state.
  void write_frame(std::span<float, kFrameSize> frame) const {
    const mjData& d = data();
    float* out = frame.data();
    for (int i = 0; i < kGantryJoints; ++i) *out++ = static_cast<float>(d.qpos[gantry_qpos_[i]]);
    for (int i = 0; i < kGantryJoints; ++i) *out++ = static_cast<float>(d.qvel[gantry_dof_[i]]);
    for (int i = 0; i < kGantryJoints; ++i) *out++ = static_cast<float>(d.actuator_force[gantry_actuator_[i]]);
    *out++ = static_cast<float>(d.qpos[finger_qpos_] / kFingerTravel * kFingerTics);
    *out++ = static_cast<float>(d.qvel[finger_dof_] / kFingerTravel * kFingerTics);
    for (int k = 0; k < 3; ++k) *out++ = static_cast<float>(d.sensordata[force_adr_ + k]);
    for (int k = 0; k < 3; ++k) *out++ = static_cast<float>(d.sensordata[torque_adr_ + k]);
    *out++ = grasp_sensor() ? 1.0f : 0.0f;
    const mjtNum* tcp = d.site_xpos + 3 * tcp_site_;
    for (int k = 0; k < 3; ++k) *out++ = static_cast<float>(tcp[k]);
    mjtNum quat[4];
    mju_mat2Quat(quat, d.site_xmat + 9 * tcp_site_);
    for (int k = 0; k < 4; ++k) *out++ = static_cast<float>(quat[k]);
    for (float a : last_command_) *out++ = a;
  }

  // The binary grasp sensor: both pads touch the same cube.
  bool grasp_sensor() const {
    const mjData& d = data();
    std::array<std::array<bool, 2>, kCubes> touching{};
    for (int i = 0; i < d.ncon; ++i) {
      const mjContact& con = d.contact[i];
      for (int p = 0; p < 2; ++p)
        for (int c = 0; c < kCubes; ++c)
          if ((con.geom1 == pad_geoms_[p] && con.geom2 == cube_geoms_[c]) ||
              (con.geom2 == pad_geoms_[p] && con.geom1 == cube_geoms_[c]))
            touching[c][p] = true;
    }
    return std::any_of(touching.begin(), touching.end(), [](const auto& t) { return t[0] && t[1]; });
  }

  // Height of a cube's lowest corner over the table: its centre's height less the
  // largest downward reach of the half-edges, sum_j h |R_zj|.
  double lowest_point(int cube) const {
    const mjData& d = data();
    const mjtNum* r = d.xmat + 9 * cube_bodies_[cube];
    const double reach = kCubeHalfEdge * (std::abs(r[6]) + std::abs(r[7]) + std::abs(r[8]));
    return d.xpos[3 * cube_bodies_[cube] + 2] - reach;
  }

  std::array<int, kGantryJoints> gantry_qpos_{}, gantry_dof_{}, gantry_actuator_{};
  int finger_qpos_ = 0, finger_dof_ = 0;
  std::array<int, 2> finger_actuators_{}, pad_geoms_{};
  std::array<int, kCubes> cube_bodies_{}, cube_geoms_{}, cube_qpos_{};
  int tcp_site_ = 0, force_adr_ = 0, torque_adr_ = 0;
  double gravity_compensation_ = 0.0;

  double finger_target_tics_ = 0.0;
  std::array<float, kActionSize> last_command_{};
  std::array<std::array<float, kFrameSize>, kHistory - 1> previous_frames_{};  // newest first
  bool history_filled_ = false;
};

}  // namespace

std::unique_ptr<Simulator> make_stacking(const Settings& settings) {
  return std::make_unique<StackingTask>(settings);
}

}  // namespace ho2::mujoco
