// The Gym locomotion reward and termination terms (Gymnasium v4) against
// hand-computed values, with each bound's edge (open or closed as Gymnasium has it).
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "../tasks/gym_terms.hpp"

using doctest::Approx;

TEST_CASE("hopper is healthy above 0.7 m, within 0.2 rad and with |state[2:]| < 100") {
  // qpos = (x, z, angle, thigh, leg, foot); x is not checked.
  std::array<double, 6> qpos = {123.0, 1.25, 0.0, 0.0, 0.0, 0.0};
  std::array<double, 6> qvel{};
  CHECK(ho2::mujoco::hopper_is_healthy(qpos, qvel));
  qpos[1] = 0.7;  // z > 0.7 is strict
  CHECK_FALSE(ho2::mujoco::hopper_is_healthy(qpos, qvel));
  qpos[1] = 0.7001;
  CHECK(ho2::mujoco::hopper_is_healthy(qpos, qvel));
  qpos[2] = 0.2;  // |angle| < 0.2 is strict
  CHECK_FALSE(ho2::mujoco::hopper_is_healthy(qpos, qvel));
  qpos[2] = -0.1999;
  CHECK(ho2::mujoco::hopper_is_healthy(qpos, qvel));
  qpos[2] = 0.0;
  qvel[0] = 100.0;  // every qvel entry, the root's included, below 100
  CHECK_FALSE(ho2::mujoco::hopper_is_healthy(qpos, qvel));
  qvel[0] = -99.99;
  CHECK(ho2::mujoco::hopper_is_healthy(qpos, qvel));
  qpos[5] = -100.0;  // joint angles too
  CHECK_FALSE(ho2::mujoco::hopper_is_healthy(qpos, qvel));
  qpos[5] = 0.0;
  qvel[3] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(ho2::mujoco::hopper_is_healthy(qpos, qvel));
}

TEST_CASE("walker2d is healthy for 0.8 < z < 2 and |angle| < 1") {
  std::array<double, 9> qpos = {-5.0, 1.25, 0.0, 0, 0, 0, 0, 0, 0};
  CHECK(ho2::mujoco::walker2d_is_healthy(qpos));
  qpos[1] = 0.8;
  CHECK_FALSE(ho2::mujoco::walker2d_is_healthy(qpos));
  qpos[1] = 2.0;
  CHECK_FALSE(ho2::mujoco::walker2d_is_healthy(qpos));
  qpos[1] = 1.9999;
  CHECK(ho2::mujoco::walker2d_is_healthy(qpos));
  qpos[2] = 1.0;
  CHECK_FALSE(ho2::mujoco::walker2d_is_healthy(qpos));
  qpos[2] = -0.9999;
  CHECK(ho2::mujoco::walker2d_is_healthy(qpos));
}

TEST_CASE("ant is healthy while finite with the torso in [0.2, 1.0]") {
  std::vector<double> qpos(15, 0.0);
  std::vector<double> qvel(14, 0.0);
  qpos[2] = 0.75;
  CHECK(ho2::mujoco::ant_is_healthy(qpos, qvel));
  qpos[2] = 0.2;  // closed interval
  CHECK(ho2::mujoco::ant_is_healthy(qpos, qvel));
  qpos[2] = 1.0;
  CHECK(ho2::mujoco::ant_is_healthy(qpos, qvel));
  qpos[2] = 0.1999;
  CHECK_FALSE(ho2::mujoco::ant_is_healthy(qpos, qvel));
  qpos[2] = 1.0001;
  CHECK_FALSE(ho2::mujoco::ant_is_healthy(qpos, qvel));
  qpos[2] = 0.5;
  qvel[7] = std::numeric_limits<double>::infinity();
  CHECK_FALSE(ho2::mujoco::ant_is_healthy(qpos, qvel));
  qvel[7] = 1e6;  // large but finite is healthy (Ant-v4 has no velocity bound)
  CHECK(ho2::mujoco::ant_is_healthy(qpos, qvel));
}

TEST_CASE("control and contact costs") {
  const std::array<double, 3> action = {1.0, -0.5, 0.25};  // squares sum to 1.3125
  CHECK(ho2::mujoco::control_cost(action, 1e-3) == Approx(1.3125e-3));
  CHECK(ho2::mujoco::control_cost(action, 0.1) == Approx(0.13125));
  CHECK(ho2::mujoco::control_cost(std::array<double, 0>{}, 0.5) == 0.0);

  // Forces clip to [-1, 1] before squaring: 1 + 1 + 0.25 + 0 = 2.25.
  const std::array<double, 4> forces = {7.0, -300.0, 0.5, 0.0};
  CHECK(ho2::mujoco::contact_cost(forces, 5e-4) == Approx(2.25 * 5e-4));
  CHECK(ho2::mujoco::clipped_contact_force(-2.0) == -1.0);
  CHECK(ho2::mujoco::clipped_contact_force(0.3) == 0.3);
}
