#pragma once
// The stacking rewards of the HO2 paper (appendix B.2): the shaping primitives stol, slin and btol
// (Eq. 10-12) and the seven named rewards built from them. Plain functions of the
// scene geometry, so they are tested against hand-computed values without physics.
//
// Distances follow the paper's convention d(A, B) = B - A: with it,
// d(G, Y) + [0, 0, 0.05] vanishes when the green cube sits 5 cm above the yellow one,
// and d_z(TCP, G) + 0.10 vanishes when the TCP is 10 cm above the green cube.
#include <array>
#include <span>

namespace ho2::mujoco {

using Vec3d = std::array<double, 3>;

// Eq. 10: 1 inside the tolerance |v| < eps, else 1 - tanh^2(atanh(sqrt(0.95)) |v| / r),
// which is 0.05 at |v| = r.
double stol(double v, double eps, double r);
// Eq. 11: 0 below eps_min, 1 above eps_max, linear in between.
double slin(double v, double eps_min, double eps_max);
// Eq. 12: 1 inside the tolerance |v| < eps, else 0.
double btol(double v, double eps);

// What the named rewards read, in metres, world frame (z up, table surface at z = 0).
struct StackingScene {
  Vec3d tcp{};     // tool centre point, between the fingertips
  Vec3d green{};   // centre of the green cube
  Vec3d yellow{};  // centre of the yellow cube
  double green_height_above_table = 0.0;  // lowest point of the green cube over the table
  bool grasp = false;                     // the gripper's binary grasp sensor
};

// The seven tasks, in the order of the reward vector.
enum class StackingRewardIndex { Reach, Grasp, Lift, PlaceWide, PlaceNarrow, Stack, StackAndLeave };
inline constexpr int kNumStackingTasks = 7;
inline constexpr std::array<const char*, kNumStackingTasks> kStackingTaskNames = {
    "reach", "grasp", "lift", "place_wide", "place_narrow", "stack", "stack_and_leave"};

// REACH(G) = stol(d(TCP, G), 0.02, 0.15).
double stacking_reach(const StackingScene& s);
// GRASP: the grasp sensor (1 when active).
double stacking_grasp(const StackingScene& s);
// LIFT(G) = slin(height of G over the table, 0.03, 0.10).
double stacking_lift(const StackingScene& s);
// PLACE_WIDE(G, Y) = stol(|d(G, Y) + [0, 0, 0.05]|, 0.01, 0.20).
double stacking_place_wide(const StackingScene& s);
// PLACE_NARROW(G, Y) = stol(|d(G, Y) + [0, 0, 0.05]|, 0.00, 0.01).
double stacking_place_narrow(const StackingScene& s);
// STACK(G, Y) = btol(d_xy(G, Y), 0.03) * btol(d_z(G, Y) + 0.05, 0.01) * (1 - GRASP).
double stacking_stack(const StackingScene& s);
// STACK_AND_LEAVE(G, Y) = stol(d_z(TCP, G) + 0.10, 0.03, 0.10) * STACK(G, Y).
double stacking_stack_and_leave(const StackingScene& s);

// Writes all seven rewards, in StackingRewardIndex order.
void stacking_rewards(const StackingScene& s, std::span<float, kNumStackingTasks> rewards);

}  // namespace ho2::mujoco
