#include "stacking_rewards.hpp"

#include <cmath>

namespace ho2::mujoco {
namespace {

// d(A, B) = B - A, the HO2 paper's distance convention (see the header).
Vec3d difference(const Vec3d& a, const Vec3d& b) { return {b[0] - a[0], b[1] - a[1], b[2] - a[2]}; }

double norm(const Vec3d& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// |d(G, Y) + [0, 0, 0.05]|: how far the green cube is from the spot 5 cm above the
// yellow one (the PLACE rewards).
double distance_to_spot_above_yellow(const StackingScene& s) {
  Vec3d d = difference(s.green, s.yellow);
  d[2] += 0.05;
  return norm(d);
}

}  // namespace

double stol(double v, double eps, double r) {
  if (std::abs(v) < eps) return 1.0;
  // atanh(sqrt(0.95)) scales |v| / r so that the reward has fallen to 0.05 at |v| = r.
  const double scale = std::atanh(std::sqrt(0.95)) / r;
  const double t = std::tanh(scale * std::abs(v));
  return 1.0 - t * t;
}

double slin(double v, double eps_min, double eps_max) {
  if (v < eps_min) return 0.0;
  if (v > eps_max) return 1.0;
  return (v - eps_min) / (eps_max - eps_min);
}

double btol(double v, double eps) { return std::abs(v) < eps ? 1.0 : 0.0; }

double stacking_reach(const StackingScene& s) { return stol(norm(difference(s.tcp, s.green)), 0.02, 0.15); }

double stacking_grasp(const StackingScene& s) { return s.grasp ? 1.0 : 0.0; }

double stacking_lift(const StackingScene& s) { return slin(s.green_height_above_table, 0.03, 0.10); }

double stacking_place_wide(const StackingScene& s) { return stol(distance_to_spot_above_yellow(s), 0.01, 0.20); }

double stacking_place_narrow(const StackingScene& s) {
  return stol(distance_to_spot_above_yellow(s), 0.00, 0.01);
}

double stacking_stack(const StackingScene& s) {
  const Vec3d d = difference(s.green, s.yellow);
  const double d_xy = std::sqrt(d[0] * d[0] + d[1] * d[1]);
  return btol(d_xy, 0.03) * btol(d[2] + 0.05, 0.01) * (1.0 - stacking_grasp(s));
}

double stacking_stack_and_leave(const StackingScene& s) {
  const double d_z = s.green[2] - s.tcp[2];  // d_z(TCP, G)
  return stol(d_z + 0.10, 0.03, 0.10) * stacking_stack(s);
}

void stacking_rewards(const StackingScene& s, std::span<float, kNumStackingTasks> rewards) {
  const auto at = [&](StackingRewardIndex i) -> float& { return rewards[static_cast<std::size_t>(i)]; };
  at(StackingRewardIndex::Reach) = static_cast<float>(stacking_reach(s));
  at(StackingRewardIndex::Grasp) = static_cast<float>(stacking_grasp(s));
  at(StackingRewardIndex::Lift) = static_cast<float>(stacking_lift(s));
  at(StackingRewardIndex::PlaceWide) = static_cast<float>(stacking_place_wide(s));
  at(StackingRewardIndex::PlaceNarrow) = static_cast<float>(stacking_place_narrow(s));
  at(StackingRewardIndex::Stack) = static_cast<float>(stacking_stack(s));
  at(StackingRewardIndex::StackAndLeave) = static_cast<float>(stacking_stack_and_leave(s));
}

}  // namespace ho2::mujoco
