#pragma once
// Where the cubes start: random, non-overlapping poses inside the basket (HO2 paper,
// B.2: three 5 cm cubes in a 20 x 20 cm basket), drawn anew at every episode start.
#include <array>
#include <span>

#include "ho2/rng.hpp"

namespace ho2::mujoco {

struct CubePlacement {
  double x = 0.0;    // centre, m (basket centred on the origin)
  double y = 0.0;
  double yaw = 0.0;  // rotation about z, rad, in [0, pi/2): a cube repeats every quarter turn
};

struct BasketLayout {
  double inner_half_width = 0.10;  // half the basket's inside width, m
  double cube_half_edge = 0.025;   // half the cubes' edge, m
  double clearance = 0.005;        // free gap kept to the walls and between cubes, m
};

// Draws one pose per entry of `cubes`, by rejection: a layout is accepted once no
// two cubes' circumscribed circles (radius half_edge * sqrt(2), so any yaw fits)
// come closer than the clearance and every circle stays that far inside the walls.
// Deterministic for a given generator state.
void place_cubes(Rng& rng, const BasketLayout& layout, std::span<CubePlacement> cubes);

}  // namespace ho2::mujoco
