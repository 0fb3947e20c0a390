#include "gym_terms.hpp"

#include <algorithm>
#include <cmath>

namespace ho2::mujoco {

bool hopper_is_healthy(std::span<const double> qpos, std::span<const double> qvel) {
  constexpr double kStateBound = 100.0;  // healthy_state_range (-100, 100)
  const auto inside = [](double v) { return -kStateBound < v && v < kStateBound; };
  const bool state_ok = std::all_of(qpos.begin() + 2, qpos.end(), inside) && std::all_of(qvel.begin(), qvel.end(), inside);
  const double z = qpos[1];
  const double angle = qpos[2];
  return state_ok && z > 0.7 && -0.2 < angle && angle < 0.2;  // healthy_z_range (0.7, inf), angle (-0.2, 0.2)
}

bool walker2d_is_healthy(std::span<const double> qpos) {
  const double z = qpos[1];
  const double angle = qpos[2];
  return 0.8 < z && z < 2.0 && -1.0 < angle && angle < 1.0;  // healthy_z_range (0.8, 2), angle (-1, 1)
}

bool ant_is_healthy(std::span<const double> qpos, std::span<const double> qvel) {
  const auto finite = [](double v) { return std::isfinite(v); };
  if (!std::all_of(qpos.begin(), qpos.end(), finite) || !std::all_of(qvel.begin(), qvel.end(), finite)) return false;
  const double z = qpos[2];
  return 0.2 <= z && z <= 1.0;  // healthy_z_range [0.2, 1.0]
}

double control_cost(std::span<const double> action, double weight) {
  double sum = 0.0;
  for (double a : action) sum += a * a;
  return weight * sum;
}

double clipped_contact_force(double f) { return std::clamp(f, -1.0, 1.0); }

double contact_cost(std::span<const double> external_forces, double weight) {
  double sum = 0.0;
  for (double f : external_forces) {
    const double c = clipped_contact_force(f);
    sum += c * c;
  }
  return weight * sum;
}

}  // namespace ho2::mujoco
