#pragma once
// ball_in_cup (HO2 paper, appendix B.2, Tables 7-8): a 7-joint arm swings a ball on a 46.5 cm string
// into the cup on its wrist (model ../models/ball_in_cup.xml).
//
// Actions (Table 7): joint velocity commands for joints 1, 2, 6 and 7 in [-2, 2]
// rad/s at 20 Hz; joints 3, 4 and 5 are fixed at zero. Observation groups (Table 8,
// without the camera images), the fixed joints reading 0:
//   "joint_pos"     7  joint positions (rad)
//   "joint_vel"     7  joint velocities (rad/s)
//   "tcp_pose"      7  position (m) and unit quaternion (w, x, y, z; w >= 0) of the
//                      cup's frame in the world
//   "last_command"  7  the clipped velocity command of the last step (rad/s), 0 after reset
// Rewards: every step all five tasks of ball_in_cup_rewards.hpp, in that order.
// Episodes last 600 steps (truncated); the MDP never terminates. A step counts as a
// success when the active task's reward is at least 0.95 (the binary tasks: 1).
#include <memory>

#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"

namespace ho2::mujoco {

std::unique_ptr<Simulator> make_ball_in_cup(const Settings& settings);

}  // namespace ho2::mujoco
