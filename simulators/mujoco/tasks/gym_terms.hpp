#pragma once
// The reward and termination terms of the Gym MuJoCo locomotion tasks, as
// Gymnasium's v4 environments compute them (docs/algorithm.md, "Gym tasks"). Plain functions
// of the physics state, so they are tested against hand-computed values.
//
// Every task's reward per control step is
//   forward_weight * x_velocity + healthy_reward - ctrl_weight * |a|^2 - contact cost
// with x_velocity = (x_after - x_before) / dt of the root's x position over one
// control step; hopper, walker2d and ant terminate when the state is not healthy.
#include <span>

namespace ho2::mujoco {

// Hopper-v4: healthy while z = qpos[1] > 0.7, |angle = qpos[2]| < 0.2 and every entry of
// state_vector()[2:] = (qpos[2:], qvel) lies strictly inside (-100, 100).
bool hopper_is_healthy(std::span<const double> qpos, std::span<const double> qvel);

// Walker2d-v4: healthy while 0.8 < z = qpos[1] < 2.0 and -1 < angle = qpos[2] < 1.
bool walker2d_is_healthy(std::span<const double> qpos);

// Ant-v4: healthy while qpos and qvel are finite and 0.2 <= torso z = qpos[2] <= 1.0
// (closed interval, unlike the planar bodies).
bool ant_is_healthy(std::span<const double> qpos, std::span<const double> qvel);

// weight * sum_i a_i^2 (Gymnasium's control_cost).
double control_cost(std::span<const double> action, double weight);

// weight * sum_i clip(f_i, -1, 1)^2 over the flattened cfrc_ext (Ant-v4's
// contact_cost with contact_force_range (-1, 1)).
double contact_cost(std::span<const double> external_forces, double weight);

// The clipped external force clip(f, -1, 1) that Ant-v4 observes and penalises.
double clipped_contact_force(double f);

}  // namespace ho2::mujoco
