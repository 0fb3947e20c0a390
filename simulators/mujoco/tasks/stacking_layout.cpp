#include "stacking_layout.hpp"

#include <cmath>
#include <numbers>

namespace ho2::mujoco {
namespace {

bool overlaps_earlier(std::span<const CubePlacement> placed, const CubePlacement& c, double min_distance) {
  for (const CubePlacement& p : placed)
    if (std::hypot(p.x - c.x, p.y - c.y) < min_distance) return true;
  return false;
}

}  // namespace

void place_cubes(Rng& rng, const BasketLayout& layout, std::span<CubePlacement> cubes) {
  const double radius = layout.cube_half_edge * std::numbers::sqrt2;
  const double reach = layout.inner_half_width - radius - layout.clearance;
  const double min_distance = 2.0 * radius + layout.clearance;
  // Redrawing the whole layout (not just the cube that overlaps) keeps every
  // accepted layout equally likely and cannot get stuck. With three 5 cm cubes in
  // the 20 x 20 cm basket about one draw in 30 is accepted: some 30 cheap draws.
  for (bool accepted = false; !accepted;) {
    accepted = true;
    for (std::size_t i = 0; i < cubes.size() && accepted; ++i) {
      CubePlacement& c = cubes[i];
      c.x = reach * (2.0 * rng.uniform() - 1.0);
      c.y = reach * (2.0 * rng.uniform() - 1.0);
      c.yaw = 0.5 * std::numbers::pi * rng.uniform();
      accepted = !overlaps_earlier(cubes.first(i), c, min_distance);
    }
  }
}

}  // namespace ho2::mujoco
