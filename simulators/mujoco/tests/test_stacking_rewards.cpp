// The stacking reward primitives (HO2 paper, Eq. 10-12) and the seven named rewards against
// hand-computed values. Reference numbers: atanh(sqrt(0.95)) = 2.178272210300875, so
// stol at |v| = r/2 is 1 - tanh^2(1.0891361...) = 0.3654879952631138 and at |v| = r
// exactly 1 - 0.95 = 0.05.
#include <doctest/doctest.h>

#include <array>
#include <string>

#include "../tasks/stacking_rewards.hpp"

using doctest::Approx;

namespace {
constexpr double kHalfRange = 0.3654879952631138;  // stol at |v| = r / 2, eps <= r / 2
}

TEST_CASE("stol is 1 strictly inside the tolerance and the tanh^2 shaping outside") {
  CHECK(ho2::mujoco::stol(0.0, 0.02, 0.15) == 1.0);
  CHECK(ho2::mujoco::stol(0.0199, 0.02, 0.15) == 1.0);
  CHECK(ho2::mujoco::stol(-0.0199, 0.02, 0.15) == 1.0);
  // |v| == eps is not inside: the shaped branch, 1 - tanh^2(2.1782722 * 0.02 / 0.15).
  CHECK(ho2::mujoco::stol(0.02, 0.02, 0.15) == Approx(0.9201732228826971).epsilon(1e-12));
  CHECK(ho2::mujoco::stol(-0.02, 0.02, 0.15) == Approx(0.9201732228826971).epsilon(1e-12));
  CHECK(ho2::mujoco::stol(0.075, 0.02, 0.15) == Approx(kHalfRange).epsilon(1e-12));
}

TEST_CASE("stol falls to 0.05 at |v| = r whatever r is") {
  for (double r : {0.01, 0.1, 0.15, 0.2, 3.0}) {
    CHECK(ho2::mujoco::stol(r, 0.0, r) == Approx(0.05).epsilon(1e-12));
    CHECK(ho2::mujoco::stol(-r, 0.0, r) == Approx(0.05).epsilon(1e-12));
    CHECK(ho2::mujoco::stol(0.5 * r, 0.0, r) == Approx(kHalfRange).epsilon(1e-12));
  }
  // Scaling v and r together leaves the value unchanged; a larger r is more lenient.
  CHECK(ho2::mujoco::stol(0.04, 0.0, 0.1) == Approx(ho2::mujoco::stol(0.08, 0.0, 0.2)).epsilon(1e-12));
  CHECK(ho2::mujoco::stol(0.05, 0.0, 0.2) > ho2::mujoco::stol(0.05, 0.0, 0.1));
  // eps = 0 (PLACE_NARROW): even v = 0 takes the shaped branch, which is 1 there.
  CHECK(ho2::mujoco::stol(0.0, 0.0, 0.01) == 1.0);
  CHECK(ho2::mujoco::stol(1.0, 0.0, 0.01) == Approx(0.0).epsilon(1e-12));
}

TEST_CASE("slin is 0 below, 1 above and linear inside its range") {
  CHECK(ho2::mujoco::slin(-1.0, 0.03, 0.10) == 0.0);
  CHECK(ho2::mujoco::slin(0.0299, 0.03, 0.10) == 0.0);
  CHECK(ho2::mujoco::slin(0.03, 0.03, 0.10) == 0.0);  // boundary: linear branch gives 0
  CHECK(ho2::mujoco::slin(0.065, 0.03, 0.10) == Approx(0.5).epsilon(1e-12));
  CHECK(ho2::mujoco::slin(0.0475, 0.03, 0.10) == Approx(0.25).epsilon(1e-12));
  CHECK(ho2::mujoco::slin(0.10, 0.03, 0.10) == 1.0);  // boundary: linear branch gives 1
  CHECK(ho2::mujoco::slin(0.1001, 0.03, 0.10) == 1.0);
  CHECK(ho2::mujoco::slin(5.0, 0.03, 0.10) == 1.0);
}

TEST_CASE("btol is 1 strictly inside the tolerance and 0 on and beyond it") {
  CHECK(ho2::mujoco::btol(0.0, 0.03) == 1.0);
  CHECK(ho2::mujoco::btol(0.0299, 0.03) == 1.0);
  CHECK(ho2::mujoco::btol(-0.0299, 0.03) == 1.0);
  CHECK(ho2::mujoco::btol(0.03, 0.03) == 0.0);
  CHECK(ho2::mujoco::btol(-0.03, 0.03) == 0.0);
  CHECK(ho2::mujoco::btol(0.5, 0.03) == 0.0);
  CHECK(ho2::mujoco::btol(0.0, 0.0) == 0.0);
}

namespace {
// Green cube 5 cm above the yellow one, gripper open and 10 cm above green: every
// stacking condition holds.
ho2::mujoco::StackingScene stacked_scene() {
  ho2::mujoco::StackingScene s;
  s.yellow = {0.02, -0.03, 0.025};
  s.green = {0.02, -0.03, 0.075};
  s.tcp = {0.02, -0.03, 0.175};
  s.green_height_above_table = 0.05;
  s.grasp = false;
  return s;
}
}  // namespace

TEST_CASE("REACH shapes the TCP's distance to the green cube") {
  ho2::mujoco::StackingScene s;
  s.green = {0.01, 0.02, 0.025};
  s.tcp = s.green;
  CHECK(ho2::mujoco::stacking_reach(s) == 1.0);
  s.tcp = {0.01, 0.02 + 0.019, 0.025};
  CHECK(ho2::mujoco::stacking_reach(s) == 1.0);
  s.tcp = {0.01 + 0.045, 0.02, 0.025 + 0.06};  // 0.075 away: r / 2
  CHECK(ho2::mujoco::stacking_reach(s) == Approx(kHalfRange).epsilon(1e-9));
  s.tcp = {0.01, 0.02, 0.025 + 0.15};  // r away
  CHECK(ho2::mujoco::stacking_reach(s) == Approx(0.05).epsilon(1e-9));
}

TEST_CASE("GRASP is the grasp sensor") {
  ho2::mujoco::StackingScene s;
  CHECK(ho2::mujoco::stacking_grasp(s) == 0.0);
  s.grasp = true;
  CHECK(ho2::mujoco::stacking_grasp(s) == 1.0);
}

TEST_CASE("LIFT rises linearly from 3 cm to 10 cm over the table") {
  ho2::mujoco::StackingScene s;
  s.green_height_above_table = 0.0;
  CHECK(ho2::mujoco::stacking_lift(s) == 0.0);
  s.green_height_above_table = 0.02;
  CHECK(ho2::mujoco::stacking_lift(s) == 0.0);
  s.green_height_above_table = 0.065;
  CHECK(ho2::mujoco::stacking_lift(s) == Approx(0.5).epsilon(1e-12));
  s.green_height_above_table = 0.12;
  CHECK(ho2::mujoco::stacking_lift(s) == 1.0);
}

TEST_CASE("PLACE_WIDE and PLACE_NARROW shape the distance to 5 cm above yellow") {
  ho2::mujoco::StackingScene s = stacked_scene();
  CHECK(ho2::mujoco::stacking_place_wide(s) == 1.0);
  CHECK(ho2::mujoco::stacking_place_narrow(s) == Approx(1.0).epsilon(1e-12));
  // At the right height but 5 cm off in xy (3-4-5): |v| = 0.05 with r = 0.20 gives
  // 1 - tanh^2(2.1782722 * 0.25).
  s.green = {s.yellow[0] + 0.03, s.yellow[1] + 0.04, s.yellow[2] + 0.05};
  CHECK(ho2::mujoco::stacking_place_wide(s) == Approx(0.7535492929536395).epsilon(1e-9));
  CHECK(ho2::mujoco::stacking_place_narrow(s) < 1e-6);
  // 5 mm off: inside PLACE_WIDE's tolerance, half range of PLACE_NARROW.
  s.green = {s.yellow[0], s.yellow[1] + 0.005, s.yellow[2] + 0.05};
  CHECK(ho2::mujoco::stacking_place_wide(s) == 1.0);
  CHECK(ho2::mujoco::stacking_place_narrow(s) == Approx(kHalfRange).epsilon(1e-9));
  // 20 cm off: PLACE_WIDE at its range.
  s.green = {s.yellow[0], s.yellow[1], s.yellow[2] + 0.25};
  CHECK(ho2::mujoco::stacking_place_wide(s) == Approx(0.05).epsilon(1e-9));
}

TEST_CASE("STACK needs green on yellow within 3 cm xy and 1 cm z, with the grasp released") {
  ho2::mujoco::StackingScene s = stacked_scene();
  CHECK(ho2::mujoco::stacking_stack(s) == 1.0);
  s.green[0] += 0.0299;
  CHECK(ho2::mujoco::stacking_stack(s) == 1.0);
  s.green[0] = s.yellow[0] + 0.031;
  CHECK(ho2::mujoco::stacking_stack(s) == 0.0);
  s = stacked_scene();
  s.green[2] = s.yellow[2] + 0.059;
  CHECK(ho2::mujoco::stacking_stack(s) == 1.0);
  s.green[2] = s.yellow[2] + 0.061;
  CHECK(ho2::mujoco::stacking_stack(s) == 0.0);
  s.green[2] = s.yellow[2] + 0.039;
  CHECK(ho2::mujoco::stacking_stack(s) == 0.0);
  s = stacked_scene();
  s.grasp = true;
  CHECK(ho2::mujoco::stacking_stack(s) == 0.0);
}

TEST_CASE("STACK_AND_LEAVE also shapes the TCP's height 10 cm over green") {
  ho2::mujoco::StackingScene s = stacked_scene();
  CHECK(ho2::mujoco::stacking_stack_and_leave(s) == 1.0);
  s.tcp[2] = s.green[2] + 0.10 - 0.029;  // inside the 3 cm tolerance
  CHECK(ho2::mujoco::stacking_stack_and_leave(s) == 1.0);
  s.tcp[2] = s.green[2] + 0.05;  // 5 cm short: r / 2 of r = 0.10
  CHECK(ho2::mujoco::stacking_stack_and_leave(s) == Approx(kHalfRange).epsilon(1e-9));
  s.tcp[2] = s.green[2] + 0.20;  // 10 cm too high: at r
  CHECK(ho2::mujoco::stacking_stack_and_leave(s) == Approx(0.05).epsilon(1e-9));
  s = stacked_scene();
  s.grasp = true;
  CHECK(ho2::mujoco::stacking_stack_and_leave(s) == 0.0);
}

TEST_CASE("the reward vector lists the seven rewards in task order") {
  ho2::mujoco::StackingScene s = stacked_scene();
  s.tcp = {s.green[0], s.green[1], s.green[2] + 0.05};
  std::array<float, ho2::mujoco::kNumStackingTasks> r{};
  ho2::mujoco::stacking_rewards(s, r);
  CHECK(r[0] == Approx(ho2::mujoco::stacking_reach(s)));
  CHECK(r[1] == 0.0f);
  CHECK(r[2] == Approx(ho2::mujoco::stacking_lift(s)));
  CHECK(r[3] == 1.0f);
  CHECK(r[4] == Approx(1.0));
  CHECK(r[5] == 1.0f);
  CHECK(r[6] == Approx(kHalfRange));
  CHECK(std::string(ho2::mujoco::kStackingTaskNames[6]) == "stack_and_leave");
}
