#include "goto_targets_bodies.hpp"

#include <stdexcept>
#include <string>

namespace ho2::mujoco {
namespace {

using enum SlotTransform;

constexpr ProprioSlot kBallProprio[] = {
    {"torso_pos", 2, 1, Copy},  // 0: height
    {"roll_pos", 0, 1, SinCos},  // 1-2
    {"steer_pos", 0, 1, SinCos},  // 3-4
    {"roll_vel", 0, 1, Copy},  // 5
    {"steer_vel", 0, 1, Copy},  // 6
    {"accelerometer", 0, 3, Copy},  // 7-9
    {"gyro", 0, 3, Copy},  // 10-12
    {"velocimeter", 0, 3, Copy},  // 13-15
};

constexpr ProprioSlot kAntProprio[] = {
    {"torso_pos", 2, 1, Copy},    // 0: height
    {"torso_zaxis", 0, 3, Copy},  // 1-3
    {"fl_foot_pos", 0, 3, Copy},  // 4-15: feet in the torso frame
    {"fr_foot_pos", 0, 3, Copy},
    {"bl_foot_pos", 0, 3, Copy},
    {"br_foot_pos", 0, 3, Copy},
    {"fl_hip_pos", 0, 1, Copy},  // 16-23: joint angles
    {"fl_ankle_pos", 0, 1, Copy},
    {"fr_hip_pos", 0, 1, Copy},
    {"fr_ankle_pos", 0, 1, Copy},
    {"bl_hip_pos", 0, 1, Copy},
    {"bl_ankle_pos", 0, 1, Copy},
    {"br_hip_pos", 0, 1, Copy},
    {"br_ankle_pos", 0, 1, Copy},
    {"fl_hip_vel", 0, 1, Copy},  // 24-31: joint velocities
    {"fl_ankle_vel", 0, 1, Copy},
    {"fr_hip_vel", 0, 1, Copy},
    {"fr_ankle_vel", 0, 1, Copy},
    {"bl_hip_vel", 0, 1, Copy},
    {"bl_ankle_vel", 0, 1, Copy},
    {"br_hip_vel", 0, 1, Copy},
    {"br_ankle_vel", 0, 1, Copy},
    {"accelerometer", 0, 3, Copy},  // 32-34
    {"gyro", 0, 3, Copy},           // 35-37
    {"velocimeter", 0, 3, Copy},    // 38-40
};

constexpr ProprioSlot kQuadProprio[] = {
    {"torso_pos", 2, 1, Copy},    // 0: height
    {"torso_zaxis", 0, 3, Copy},  // 1-3
    {"fl_foot_pos", 0, 3, Copy},  // 4-15: feet in the torso frame
    {"fr_foot_pos", 0, 3, Copy},
    {"bl_foot_pos", 0, 3, Copy},
    {"br_foot_pos", 0, 3, Copy},
    {"fl_hip_yaw_pos", 0, 1, Copy},  // 16-27: joint angles
    {"fl_hip_pitch_pos", 0, 1, Copy},
    {"fl_knee_pos", 0, 1, Copy},
    {"fr_hip_yaw_pos", 0, 1, Copy},
    {"fr_hip_pitch_pos", 0, 1, Copy},
    {"fr_knee_pos", 0, 1, Copy},
    {"bl_hip_yaw_pos", 0, 1, Copy},
    {"bl_hip_pitch_pos", 0, 1, Copy},
    {"bl_knee_pos", 0, 1, Copy},
    {"br_hip_yaw_pos", 0, 1, Copy},
    {"br_hip_pitch_pos", 0, 1, Copy},
    {"br_knee_pos", 0, 1, Copy},
    {"fl_hip_yaw_vel", 0, 1, Copy},  // 28-39: joint velocities
    {"fl_hip_pitch_vel", 0, 1, Copy},
    {"fl_knee_vel", 0, 1, Copy},
    {"fr_hip_yaw_vel", 0, 1, Copy},
    {"fr_hip_pitch_vel", 0, 1, Copy},
    {"fr_knee_vel", 0, 1, Copy},
    {"bl_hip_yaw_vel", 0, 1, Copy},
    {"bl_hip_pitch_vel", 0, 1, Copy},
    {"bl_knee_vel", 0, 1, Copy},
    {"br_hip_yaw_vel", 0, 1, Copy},
    {"br_hip_pitch_vel", 0, 1, Copy},
    {"br_knee_vel", 0, 1, Copy},
    {"accelerometer", 0, 3, Copy},  // 40-42
    {"gyro", 0, 3, Copy},           // 43-45
    {"velocimeter", 0, 3, Copy},    // 46-48
    {"fl_foot_touch", 0, 1, Copy},  // 49-52: foot contact force
    {"fr_foot_touch", 0, 1, Copy},
    {"bl_foot_touch", 0, 1, Copy},
    {"br_foot_touch", 0, 1, Copy},
    {"fl_foot_world", 2, 1, Copy},  // 53-56: foot heights
    {"fr_foot_world", 2, 1, Copy},
    {"bl_foot_world", 2, 1, Copy},
    {"br_foot_world", 2, 1, Copy},
};

constexpr const char* kBallReach[] = {"torso_site"};
constexpr const char* kLeggedReach[] = {"torso_site", "fl_foot", "fr_foot", "bl_foot", "br_foot"};

constexpr int total_size(std::span<const ProprioSlot> slots) {
  int n = 0;
  for (const ProprioSlot& s : slots) n += s.size();
  return n;
}

// Table 9: Proprioception (Ball) 16, (Ant) 41, (Quad) 57.
static_assert(total_size(kBallProprio) == 16);
static_assert(total_size(kAntProprio) == 41);
static_assert(total_size(kQuadProprio) == 57);
static_assert(std::size(kLeggedReach) <= kMaxReachSites);

constexpr GotoBody kBodies[] = {
    {"ball", "goto_ball.xml", RootKind::Planar, 16, kBallProprio, kBallReach},
    {"ant", "goto_ant.xml", RootKind::Free, 41, kAntProprio, kLeggedReach},
    {"quad", "goto_quad.xml", RootKind::Free, 57, kQuadProprio, kLeggedReach},
};

}  // namespace

const GotoBody& goto_body(std::string_view name) {
  for (const GotoBody& body : kBodies)
    if (name == body.name) return body;
  throw std::invalid_argument("mujoco goto_targets: unknown body '" + std::string(name) + "' (ball|ant|quad)");
}

}  // namespace ho2::mujoco
