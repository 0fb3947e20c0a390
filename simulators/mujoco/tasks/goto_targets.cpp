#include "tasks/goto_targets.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ho2/rng.hpp"
#include "model_lookup.hpp"
#include "mujoco_task.hpp"
#include "tasks/goto_targets_bodies.hpp"

namespace ho2::mujoco {
namespace {

// Legit joint speeds stay well below this (rad/s, m/s); beyond it the state is a blow-up.
constexpr double kMaxSpeed = 200.0;

constexpr double kWallHalfThickness = 0.1;  // the wall boxes of goto_room.xml
constexpr double kWallHalfHeight = 0.25;
constexpr double kTargetHeight = 0.005;
constexpr const char* kWalls[] = {"wall_east", "wall_west", "wall_north", "wall_south"};
constexpr const char* kTargets[] = {"target_0", "target_1", "target_2"};

class GotoTargets final : public MujocoTask {
 public:
  GotoTargets(const Settings& settings, const GotoBody& body)
      : MujocoTask(settings, {body.model_file, static_cast<int>(settings.get_int("substeps")),
                              static_cast<int>(settings.get_int("max_episode_steps")), kMaxSpeed}),
        geometry_(goto_targets_settings_from(settings)),
        proprio_size_(body.proprio_size),
        root_(body.root) {
    const mjModel& m = model();
    for (const ProprioSlot& slot : body.proprio) {
      const int id = require_id(m, mjOBJ_SENSOR, slot.sensor);
      if (slot.first + slot.count > m.sensor_dim[id])
        throw std::logic_error(std::string("mujoco goto_targets: sensor '") + slot.sensor + "' is too short");
      proprio_.push_back({m.sensor_adr[id] + slot.first, slot.count, slot.transform});
    }
    num_reach_ = static_cast<int>(body.reach_sites.size());
    for (int i = 0; i < num_reach_; ++i) reach_sites_[i] = require_id(m, mjOBJ_SITE, body.reach_sites[i]);
    torso_site_ = require_id(m, mjOBJ_SITE, "torso_site");
    for (int i = 0; i < 4; ++i) walls_[i] = require_mocap(m, kWalls[i]);
    for (int i = 0; i < kGotoNumTargets; ++i) targets_[i] = require_mocap(m, kTargets[i]);
    if (root_ == RootKind::Planar) {
      root_qpos_[0] = m.jnt_qposadr[require_id(m, mjOBJ_JOINT, "root_x")];
      root_qpos_[1] = m.jnt_qposadr[require_id(m, mjOBJ_JOINT, "root_y")];
      root_qpos_[2] = m.jnt_qposadr[require_id(m, mjOBJ_JOINT, "steer")];
    } else {
      root_qpos_[0] = m.jnt_qposadr[require_id(m, mjOBJ_JOINT, "root")];
    }

    EnvSpec spec;
    set_goto_targets_layout(spec, proprio_size_);
    spec.action_size = m.nu;
    set_spec(std::move(spec));
  }

 private:
  struct SlotSource {
    int adr;  // first value in mjData::sensordata
    int count;
    SlotTransform transform;
  };

  void start_episode(Rng& rng) override {
    const mjModel& m = model();
    mjData& d = mutable_data();
    layout_ = sample_goto_targets_layout(geometry_, rng);

    const double wall = geometry_.room_half_size + kWallHalfThickness;
    const double wall_centres[4][2] = {{wall, 0}, {-wall, 0}, {0, wall}, {0, -wall}};
    for (int i = 0; i < 4; ++i) {
      mjtNum* p = d.mocap_pos + 3 * walls_[i];
      p[0] = wall_centres[i][0];
      p[1] = wall_centres[i][1];
      p[2] = kWallHalfHeight;
    }
    for (int i = 0; i < kGotoNumTargets; ++i) {
      mjtNum* p = d.mocap_pos + 3 * targets_[i];
      p[0] = layout_.targets[i].x;
      p[1] = layout_.targets[i].y;
      p[2] = kTargetHeight;
    }

    // Limited joints whose model pose lies outside their range (the legs' pitch
    // joints start at 0, below 30 degrees) start at the nearest limit.
    for (int j = 0; j < m.njnt; ++j) {
      if (!m.jnt_limited[j] || (m.jnt_type[j] != mjJNT_HINGE && m.jnt_type[j] != mjJNT_SLIDE)) continue;
      mjtNum& q = d.qpos[m.jnt_qposadr[j]];
      q = std::clamp(q, m.jnt_range[2 * j], m.jnt_range[2 * j + 1]);
    }

    const double yaw = layout_.spawn_yaw;
    if (root_ == RootKind::Planar) {
      d.qpos[root_qpos_[0]] = layout_.spawn.x;
      d.qpos[root_qpos_[1]] = layout_.spawn.y;
      d.qpos[root_qpos_[2]] = yaw;
    } else {
      mjtNum* q = d.qpos + root_qpos_[0];  // x y z, then the quaternion w x y z
      q[0] = layout_.spawn.x;
      q[1] = layout_.spawn.y;
      q[3] = std::cos(0.5 * yaw);
      q[4] = 0;
      q[5] = 0;
      q[6] = std::sin(0.5 * yaw);
    }
  }

  void write_observation(std::span<float> observation) const override {
    const mjData& d = data();
    int k = 0;
    for (const SlotSource& s : proprio_) {
      for (int i = 0; i < s.count; ++i) {
        const mjtNum v = d.sensordata[s.adr + i];
        if (s.transform == SlotTransform::SinCos) {
          observation[k++] = static_cast<float>(std::sin(v));
          observation[k++] = static_cast<float>(std::cos(v));
        } else {
          observation[k++] = static_cast<float>(v);
        }
      }
    }
    const mjtNum* p = d.site_xpos + 3 * torso_site_;
    const mjtNum* r = d.site_xmat + 9 * torso_site_;  // row-major: r[0] = x_x, r[3] = x_y
    write_egocentric_targets(layout_, {p[0], p[1], p[2]}, std::atan2(r[3], r[0]),
                             observation.subspan(proprio_size_, kGotoTargetsObsSize));
    write_task_one_hot(active_task(), observation.subspan(proprio_size_ + kGotoTargetsObsSize, kGotoTaskObsSize));
  }

  TaskOutcome evaluate(std::span<float> rewards) const override {
    const mjData& d = data();
    std::array<PlanarPoint, kMaxReachSites> points{};
    for (int i = 0; i < num_reach_; ++i)
      points[i] = {d.site_xpos[3 * reach_sites_[i]], d.site_xpos[3 * reach_sites_[i] + 1]};
    const bool reached = write_goto_rewards(layout_, geometry_.target_half_size,
                                            std::span<const PlanarPoint>(points.data(), num_reach_),
                                            active_task(), rewards);
    // Reaching the target pays every step and never ends the episode (ho2/tasks/goto_targets.hpp).
    return {.terminated = false, .success = reached};
  }

  GotoTargetsSettings geometry_;
  int proprio_size_;
  RootKind root_;
  std::vector<SlotSource> proprio_;
  std::array<int, kMaxReachSites> reach_sites_{};
  int num_reach_ = 0;
  int torso_site_ = 0;
  std::array<int, 4> walls_{};
  std::array<int, kGotoNumTargets> targets_{};
  std::array<int, 3> root_qpos_{};
  GotoTargetsLayout layout_;
};

}  // namespace

std::unique_ptr<Simulator> make_goto_targets(const Settings& settings) {
  return std::make_unique<GotoTargets>(settings, goto_body(settings.get_string("body")));
}

}  // namespace ho2::mujoco
