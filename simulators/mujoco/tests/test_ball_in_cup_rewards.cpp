// The five ball-in-cup rewards (HO2 paper, B.2) against hand-computed values, with each
// branch's edge: strict inequalities at B_z = 0, 0.17, 0.3 and at ||B_xy|| = 0.11.
// Reference numbers: k = atanh(sqrt(0.95)) / 0.5 = 4.35654442060175, so BALL_NEAR_RIM
// at distance d from (0, 0, 0.17) is 1 - tanh^2(k d): d = 0.17 -> 0.6037107288791563,
// d = 0.25 -> 0.3654879952631138, d = 0.1 -> 0.8318705171632889, d = 0.5 -> 0.05.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <string>

#include "../tasks/ball_in_cup_rewards.hpp"

using doctest::Approx;
using ho2::mujoco::CupFramePoint;

TEST_CASE("CATCH is 1 strictly inside the cup's volume") {
  CHECK(ho2::mujoco::ball_in_cup_catch({0.0, 0.0, 0.0245}) == 1.0);  // resting on the bottom
  CHECK(ho2::mujoco::ball_in_cup_catch({0.0, 0.0, 0.1699}) == 1.0);
  CHECK(ho2::mujoco::ball_in_cup_catch({0.0, 0.0, 0.17}) == 0.0);  // 0.17 > B_z is strict
  CHECK(ho2::mujoco::ball_in_cup_catch({0.0, 0.0, 0.0001}) == 1.0);
  CHECK(ho2::mujoco::ball_in_cup_catch({0.0, 0.0, 0.0}) == 0.0);  // B_z > 0 is strict
  CHECK(ho2::mujoco::ball_in_cup_catch({0.0, 0.0, -0.485}) == 0.0);  // hanging below
  // Radius: ||B_xy|| < 0.11, whatever the direction.
  CHECK(ho2::mujoco::ball_in_cup_catch({0.1099, 0.0, 0.1}) == 1.0);
  CHECK(ho2::mujoco::ball_in_cup_catch({0.11, 0.0, 0.1}) == 0.0);
  CHECK(ho2::mujoco::ball_in_cup_catch({0.0, -0.1101, 0.1}) == 0.0);
  const double diagonal_inside = 0.1099 / std::sqrt(2.0);
  const double diagonal_outside = 0.1101 / std::sqrt(2.0);
  CHECK(ho2::mujoco::ball_in_cup_catch({diagonal_inside, diagonal_inside, 0.1}) == 1.0);
  CHECK(ho2::mujoco::ball_in_cup_catch({diagonal_outside, -diagonal_outside, 0.1}) == 0.0);
  // A 3-4-5 triangle: ||(0.06, 0.08)|| = 0.10 is inside, ||(0.0666, 0.0888)|| = 0.111 is not.
  CHECK(ho2::mujoco::ball_in_cup_catch({0.06, 0.08, 0.1}) == 1.0);
  CHECK(ho2::mujoco::ball_in_cup_catch({0.0666, 0.0888, 0.1}) == 0.0);
}

TEST_CASE("BALL_ABOVE_BASE, BALL_ABOVE_RIM and BALL_NEAR_MAX are strict height thresholds") {
  CHECK(ho2::mujoco::ball_above_base({0.0, 0.0, 0.0}) == 0.0);
  CHECK(ho2::mujoco::ball_above_base({0.0, 0.0, 1e-9}) == 1.0);
  CHECK(ho2::mujoco::ball_above_base({5.0, 5.0, 1e-9}) == 1.0);  // outside the cup counts
  CHECK(ho2::mujoco::ball_above_base({0.0, 0.0, -0.3}) == 0.0);

  CHECK(ho2::mujoco::ball_above_rim({0.0, 0.0, 0.17}) == 0.0);
  CHECK(ho2::mujoco::ball_above_rim({0.0, 0.0, 0.1701}) == 1.0);
  CHECK(ho2::mujoco::ball_above_rim({0.3, 0.0, 0.1701}) == 1.0);
  CHECK(ho2::mujoco::ball_above_rim({0.0, 0.0, 0.1}) == 0.0);

  CHECK(ho2::mujoco::ball_near_max({0.0, 0.0, 0.3}) == 0.0);
  CHECK(ho2::mujoco::ball_near_max({0.0, 0.0, 0.3001}) == 1.0);
  CHECK(ho2::mujoco::ball_near_max({0.0, 0.0, 0.465}) == 1.0);  // the string's full length
  CHECK(ho2::mujoco::ball_near_max({0.0, 0.0, 0.2}) == 0.0);
}

TEST_CASE("BALL_NEAR_RIM is 1 at the centre of the opening and 0.05 at 0.5 m from it") {
  CHECK(ho2::mujoco::ball_near_rim({0.0, 0.0, 0.17}) == 1.0);
  CHECK(ho2::mujoco::ball_near_rim({0.0, 0.0, 0.67}) == Approx(0.05).epsilon(1e-12));
  CHECK(ho2::mujoco::ball_near_rim({0.3, 0.4, 0.17}) == Approx(0.05).epsilon(1e-12));
  CHECK(ho2::mujoco::ball_near_rim({0.0, 0.0, 0.0}) == Approx(0.6037107288791563).epsilon(1e-12));
  CHECK(ho2::mujoco::ball_near_rim({0.15, 0.0, 0.37}) == Approx(0.3654879952631138).epsilon(1e-12));
  CHECK(ho2::mujoco::ball_near_rim({0.0, -0.06, 0.09}) == Approx(0.8318705171632889).epsilon(1e-12));
  // Symmetric about the opening's centre, decreasing with distance.
  CHECK(ho2::mujoco::ball_near_rim({0.0, 0.0, 0.27}) == Approx(ho2::mujoco::ball_near_rim({0.0, 0.0, 0.07})));
  CHECK(ho2::mujoco::ball_near_rim({0.0, 0.0, 0.3}) < ho2::mujoco::ball_near_rim({0.0, 0.0, 0.2}));
}

TEST_CASE("the reward vector holds the five rewards in task-name order") {
  CHECK(std::string(ho2::mujoco::kBallInCupTaskNames[0]) == "catch");
  CHECK(std::string(ho2::mujoco::kBallInCupTaskNames[1]) == "ball_above_base");
  CHECK(std::string(ho2::mujoco::kBallInCupTaskNames[2]) == "ball_above_rim");
  CHECK(std::string(ho2::mujoco::kBallInCupTaskNames[3]) == "ball_near_max");
  CHECK(std::string(ho2::mujoco::kBallInCupTaskNames[4]) == "ball_near_rim");

  std::array<float, ho2::mujoco::kNumBallInCupTasks> rewards{};
  ho2::mujoco::ball_in_cup_rewards({0.0, 0.0, 0.1}, rewards);  // inside, 0.07 below the opening
  CHECK(rewards[0] == 1.0f);
  CHECK(rewards[1] == 1.0f);
  CHECK(rewards[2] == 0.0f);
  CHECK(rewards[3] == 0.0f);
  CHECK(rewards[4] == Approx(ho2::mujoco::ball_near_rim({0.0, 0.0, 0.1})));

  ho2::mujoco::ball_in_cup_rewards({0.2, 0.0, 0.35}, rewards);  // high above, beside the cup
  CHECK(rewards[0] == 0.0f);
  CHECK(rewards[1] == 1.0f);
  CHECK(rewards[2] == 1.0f);
  CHECK(rewards[3] == 1.0f);

  ho2::mujoco::ball_in_cup_rewards({0.0, 0.0, -0.485}, rewards);  // hanging at rest
  CHECK(rewards[0] == 0.0f);
  CHECK(rewards[1] == 0.0f);
  CHECK(rewards[2] == 0.0f);
  CHECK(rewards[3] == 0.0f);
  CHECK(rewards[4] == Approx(0.013201661571979328).epsilon(1e-6));  // distance 0.655
}
