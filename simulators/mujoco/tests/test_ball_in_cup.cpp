// ball_in_cup through the Simulator interface and with the ball placed directly:
// spec (Tables 7-8), the ball hanging at rest below the cup (BALL_ABOVE_BASE = 0),
// a ball inside the cup giving CATCH = 1, the arm holding still under a zero
// command, the velocity commands being tracked, determinism, the 600-step limit.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "ho2/settings.hpp"
#include "../tasks/ball_in_cup_task.hpp"
#include "mujoco_test_settings.hpp"

using doctest::Approx;
using ho2::mujoco::BallInCupTask;

namespace {

ho2::Settings cup_settings() {
  return mujoco_settings({"task=ball_in_cup"});
}

constexpr int kJointPos = 0, kJointVel = 7, kTcp = 14, kCommand = 21;
constexpr int kCatch = 0, kAboveBase = 1;

}  // namespace

TEST_CASE("ball_in_cup spec follows Tables 7 and 8") {
  BallInCupTask task(cup_settings());
  const ho2::EnvSpec& spec = task.spec();
  CHECK(spec.observation_size == 28);
  REQUIRE(spec.groups.size() == 4);
  const std::array<std::string, 4> names = {"joint_pos", "joint_vel", "tcp_pose", "last_command"};
  const std::array<int, 4> offsets = {0, 7, 14, 21};
  const std::array<int, 4> sizes = {7, 7, 7, 7};
  for (int g = 0; g < 4; ++g) {
    CHECK(spec.groups[g].name == names[g]);
    CHECK(spec.groups[g].offset == offsets[g]);
    CHECK(spec.groups[g].size == sizes[g]);
  }
  CHECK(spec.action_size == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(spec.action_low[i] == -2.0f);
    CHECK(spec.action_high[i] == 2.0f);
  }
  const std::vector<std::string> tasks = {"catch", "ball_above_base", "ball_above_rim", "ball_near_max",
                                          "ball_near_rim"};
  CHECK(spec.task_names == tasks);
  CHECK(spec.max_episode_steps == 600);
  CHECK(spec.control_dt == Approx(0.05));  // 20 Hz
}

TEST_CASE("at rest the ball hangs below the cup and the arm holds still") {
  BallInCupTask task(cup_settings());
  std::vector<float> obs(28), start(28), rewards(5);
  const std::vector<float> zero(4, 0.0f);
  task.reset(4, 1, obs);
  start = obs;
  // Hanging on the taut string below the bearing, 2 cm under the cup's bottom.
  const ho2::mujoco::CupFramePoint b0 = task.ball_in_cup_frame();
  CHECK(b0[2] == Approx(-0.485).epsilon(1e-3));
  CHECK(std::hypot(b0[0], b0[1]) < 0.05);
  // The cup opens upwards: its frame's z axis is world z, the TCP quaternion a pure yaw.
  CHECK(std::abs(obs[kTcp + 4]) < 0.05);
  CHECK(std::abs(obs[kTcp + 5]) < 0.05);
  for (int t = 0; t < 200; ++t) {
    const ho2::StepResult r = task.step(zero, obs, rewards);
    REQUIRE_FALSE(r.terminated);
    REQUIRE_FALSE(r.truncated);
    CHECK(rewards[kAboveBase] == 0.0f);
    CHECK(rewards[kCatch] == 0.0f);
    CHECK_FALSE(r.success);
  }
  const ho2::mujoco::CupFramePoint b = task.ball_in_cup_frame();
  CHECK(b[2] == Approx(-0.485).epsilon(5e-3));
  // 10 s of zero command: the actuated joints drift by less than 0.02 rad.
  for (int slot : {0, 1, 5, 6}) CHECK(std::abs(obs[kJointPos + slot] - start[kJointPos + slot]) < 0.02f);
  // The fixed joints 3, 4 and 5 read 0 everywhere (Table 8's note).
  for (int slot : {2, 3, 4}) {
    CHECK(obs[kJointPos + slot] == 0.0f);
    CHECK(obs[kJointVel + slot] == 0.0f);
    CHECK(obs[kCommand + slot] == 0.0f);
  }
  const float qnorm = std::sqrt(obs[kTcp + 3] * obs[kTcp + 3] + obs[kTcp + 4] * obs[kTcp + 4] +
                                obs[kTcp + 5] * obs[kTcp + 5] + obs[kTcp + 6] * obs[kTcp + 6]);
  CHECK(qnorm == Approx(1.0f).epsilon(1e-5));
  CHECK(obs[kTcp + 3] >= 0.0f);
}

TEST_CASE("a ball placed inside the cup gives CATCH = 1 and stays caught at rest") {
  BallInCupTask task(cup_settings());
  std::vector<float> obs(28), rewards(5);
  const std::vector<float> zero(4, 0.0f);
  task.reset(9, 0, obs);  // active task: catch
  task.place_ball({0.0, 0.0, 0.03});  // just above the bottom (ball radius 0.0245)
  const ho2::mujoco::CupFramePoint placed = task.ball_in_cup_frame();
  CHECK(placed[2] == Approx(0.03).epsilon(1e-9));
  for (int t = 0; t < 40; ++t) {
    const ho2::StepResult r = task.step(zero, obs, rewards);
    REQUIRE_FALSE(r.blew_up);
    CHECK(rewards[kCatch] == 1.0f);
    CHECK(rewards[kAboveBase] == 1.0f);
    CHECK(rewards[2] == 0.0f);  // below the rim
    CHECK(r.success);
  }
  // It settles on the cup's bottom.
  const ho2::mujoco::CupFramePoint b = task.ball_in_cup_frame();
  CHECK(b[2] == Approx(0.0245).epsilon(0.05));
  CHECK(std::hypot(b[0], b[1]) < 0.11);
}

TEST_CASE("velocity commands are tracked and reported as the last command") {
  BallInCupTask task(cup_settings());
  std::vector<float> obs(28), rewards(5);
  task.reset(1, 0, obs);
  for (int i = 0; i < 7; ++i) CHECK(obs[kCommand + i] == 0.0f);
  // Joint 1 (base yaw) at 0.5 rad/s, joint 7 (flange roll) at 5 rad/s, clipped to 2.
  const std::vector<float> command = {0.5f, 0.0f, 0.0f, 5.0f};
  const float j1_start = obs[kJointPos + 0];
  for (int t = 0; t < 10; ++t) task.step(command, obs, rewards);
  CHECK(obs[kCommand + 0] == 0.5f);
  CHECK(obs[kCommand + 6] == 2.0f);
  CHECK(obs[kJointVel + 0] == Approx(0.5f).epsilon(0.05));
  CHECK(obs[kJointVel + 6] == Approx(2.0f).epsilon(0.05));
  CHECK(obs[kJointPos + 0] - j1_start == Approx(0.5f * 0.5f).epsilon(0.1));  // 10 steps of 0.05 s
}

TEST_CASE("ball_in_cup is deterministic and truncates at 600 steps without terminating") {
  BallInCupTask a(cup_settings());
  BallInCupTask b(cup_settings());
  std::vector<float> obs_a(28), obs_b(28), rew_a(5), rew_b(5), action(4);
  a.reset(21, 4, obs_a);
  b.reset(21, 4, obs_b);
  CHECK(obs_a == obs_b);
  int steps = 0;
  bool saw_ball_above_base = false;
  for (;;) {
    // Full-range swinging of the shoulder and wrist.
    for (int i = 0; i < 4; ++i) action[i] = 2.0f * static_cast<float>(std::sin(0.4 * steps + 1.3 * i));
    const ho2::StepResult ra = a.step(action, obs_a, rew_a);
    const ho2::StepResult rb = b.step(action, obs_b, rew_b);
    ++steps;
    REQUIRE(obs_a == obs_b);
    REQUIRE(rew_a == rew_b);
    REQUIRE_FALSE(ra.blew_up);
    REQUIRE_FALSE(ra.terminated);
    CHECK(ra.truncated == rb.truncated);
    saw_ball_above_base = saw_ball_above_base || rew_a[kAboveBase] == 1.0f;
    for (float v : obs_a) REQUIRE(std::isfinite(v));
    if (ra.truncated) break;
  }
  CHECK(steps == 600);
  CHECK(saw_ball_above_base);  // the swinging throws the ball above the cup's bottom plane
  // Reset after the episode replays it.
  a.reset(21, 4, obs_a);
  b.reset(21, 4, obs_b);
  CHECK(obs_a == obs_b);
}
