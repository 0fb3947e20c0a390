// The physics is real: the ball rolls along its heading and steers, the ant stands
// under zero action and its motors move its joints and lift its torso, and reaching
// a target pays +60 with success (the episode goes on: goto episodes never terminate).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bullet_test_support.hpp"

namespace {

using bullet_test::Buffers;
using ho2::BulletBodyKind;

// Ball proprio slots (simulators/mujoco/README.md).
constexpr int kBallRollRate = 5;
constexpr int kBallSteerRate = 6;
constexpr int kBallVelocimeter = 13;
constexpr int kBallTargets = 16;
// Ant proprio slots.
constexpr int kAntHeight = 0;
constexpr int kAntZAxis = 1;
constexpr int kAntJointAngles = 16;

// Steers towards the active target (ego-centric slots) and rolls at full torque
// once roughly facing it.
void drive_ball(const std::vector<float>& obs, int task, std::vector<float>& action) {
  const double forward = obs[kBallTargets + 3 * task];
  const double left = obs[kBallTargets + 3 * task + 1];
  const double bearing = std::atan2(left, forward);
  action[0] = static_cast<float>(std::clamp(4.0 * bearing - 0.5 * obs[kBallSteerRate], -1.0, 1.0));
  action[1] = std::abs(bearing) < 0.5 ? 1.0f : 0.2f;
}

}  // namespace

TEST_CASE("bullet ball: a forward roll torque rolls it forwards along its heading") {
  auto config = bullet_test::config_for(BulletBodyKind::Ball);
  config.geometry = {50.0, 0.5, 1.5, 0.5};  // room to roll for 5 s without a wall
  ho2::BulletGotoTargets sim(config);
  Buffers b(sim.spec());
  sim.reset(4, 0, b.observation);
  const auto& layout = sim.layout();
  const double hx = std::cos(layout.spawn_yaw);
  const double hy = std::sin(layout.spawn_yaw);
  b.action = {0.0f, 1.0f};
  for (int t = 0; t < 100; ++t) {
    const ho2::StepResult r = sim.step(b.action, b.observation, b.rewards);
    REQUIRE_FALSE(r.blew_up);
  }
  const btVector3 p = sim.scene().body().torso().position;
  const double dx = p.x() - layout.spawn.x;
  const double dy = p.y() - layout.spawn.y;
  CHECK(hx * dx + hy * dy > 7.0);                 // 5 s at up to 2.5 m/s
  CHECK(std::abs(-hy * dx + hx * dy) < 0.05);     // no drift sideways
  // Terminal speed: roll gear 2 N m against roll damping 0.2 N m s/rad gives
  // 10 rad/s, i.e. 2.5 m/s on a 0.25 m ball (MuJoCo's goto_ball.xml).
  CHECK(b.observation[kBallRollRate] == doctest::Approx(10.0).epsilon(0.05));
  CHECK(b.observation[kBallVelocimeter] == doctest::Approx(2.5).epsilon(0.05));
  CHECK(std::abs(b.observation[kBallVelocimeter + 1]) < 0.05);
}

TEST_CASE("bullet ball: a steer torque turns the heading") {
  ho2::BulletGotoTargets sim(bullet_test::config_for(BulletBodyKind::Ball));
  Buffers b(sim.spec());
  sim.reset(5, 0, b.observation);
  const double yaw0 = sim.layout().spawn_yaw;
  b.action = {1.0f, 0.0f};
  for (int t = 0; t < 10; ++t) sim.step(b.action, b.observation, b.rewards);
  CHECK(b.observation[kBallSteerRate] > 0.5f);
  const double yaw = std::atan2(b.observation[3], b.observation[4]);
  CHECK(std::remainder(yaw - yaw0, 2 * M_PI) > 0.1);
}

TEST_CASE("bullet ball: driving to the active target pays +60 and succeeds without ending the episode") {
  for (int task = 0; task < 3; ++task) {
    CAPTURE(task);
    ho2::BulletGotoTargets sim(bullet_test::config_for(BulletBodyKind::Ball));
    Buffers b(sim.spec());
    sim.reset(30 + task, task, b.observation);
    ho2::StepResult r;
    int steps = 0;
    while (!(r.success || r.terminated || r.truncated)) {
      drive_ball(b.observation, task, b.action);
      r = sim.step(b.action, b.observation, b.rewards);
      ++steps;
    }
    CHECK(r.success);
    CHECK_FALSE(r.terminated);
    CHECK_FALSE(r.truncated);
    CHECK(b.rewards[task] == 60.0f);
    for (float reward : b.rewards) CHECK((reward == 0.0f || reward == 60.0f));
    MESSAGE("ball reached target " << task << " in " << steps << " steps");
  }
}

TEST_CASE("bullet ant: stands upright under zero action") {
  ho2::BulletGotoTargets sim(bullet_test::config_for(BulletBodyKind::Ant));
  Buffers b(sim.spec());
  sim.reset(6, 0, b.observation);
  std::fill(b.action.begin(), b.action.end(), 0.0f);
  for (int t = 0; t < 300; ++t) {
    const ho2::StepResult r = sim.step(b.action, b.observation, b.rewards);
    REQUIRE_FALSE(r.blew_up);
    REQUIRE_FALSE(r.terminated);
  }
  CHECK(b.observation[kAntZAxis + 2] > 0.99f);  // torso z axis still vertical
  CHECK(b.observation[kAntHeight] > 0.3f);      // resting on its feet, torso off the floor
  for (int leg = 0; leg < 4; ++leg)             // feet below the torso
    CHECK(b.observation[4 + 3 * leg + 2] < -0.2f);
}

TEST_CASE("bullet ant: ankle motors lift the torso, hip motors swing the legs to their limits") {
  ho2::BulletGotoTargets sim(bullet_test::config_for(BulletBodyKind::Ant));
  Buffers b(sim.spec());
  sim.reset(8, 0, b.observation);
  std::fill(b.action.begin(), b.action.end(), 0.0f);
  for (int t = 0; t < 40; ++t) sim.step(b.action, b.observation, b.rewards);
  const float resting_height = b.observation[kAntHeight];
  for (int leg = 0; leg < 4; ++leg) {
    b.action[2 * leg] = 1.0f;      // hip to +30 degrees
    b.action[2 * leg + 1] = 1.0f;  // ankle towards 70 degrees: feet down
  }
  for (int t = 0; t < 40; ++t) {
    const ho2::StepResult r = sim.step(b.action, b.observation, b.rewards);
    REQUIRE_FALSE(r.blew_up);
  }
  CHECK(b.observation[kAntHeight] > resting_height + 0.1f);
  CHECK(b.observation[kAntZAxis + 2] > 0.95f);
  for (int leg = 0; leg < 4; ++leg) {
    CHECK(b.observation[kAntJointAngles + 2 * leg] == doctest::Approx(M_PI / 6).epsilon(0.05));
    CHECK(b.observation[kAntJointAngles + 2 * leg + 1] > 1.0f);  // > 57 degrees
  }
}

TEST_CASE("bullet ant: a foot inside the active target's square pays +60 and succeeds, without termination") {
  // Targets 0.6 m from the spawn with squares of half side 0.4: the torso centre
  // (at least 0.6 m away, more than the 0.57 m half diagonal) is outside every
  // square, but the feet, 1.06 m out along the diagonals, often fall inside one.
  auto config = bullet_test::config_for(BulletBodyKind::Ant);
  config.geometry = {2.0, 0.4, 0.6, 0.9};
  ho2::BulletGotoTargets sim(config);
  Buffers b(sim.spec());
  std::fill(b.action.begin(), b.action.end(), 0.0f);
  int found = 0;
  for (std::uint64_t seed = 0; seed < 40 && found < 3; ++seed) {
    sim.reset(seed, 0, b.observation);
    sim.step(b.action, b.observation, b.rewards);
    for (int target = 0; target < 3; ++target) {
      if (b.rewards[target] == 0.0f) continue;
      CAPTURE(seed);
      CHECK(b.rewards[target] == 60.0f);
      const btVector3 torso = sim.scene().body().torso().position;
      const ho2::PlanarPoint centre{torso.x(), torso.y()};
      CHECK_FALSE(ho2::inside_target_square(sim.layout().targets[target], 0.4, centre));
      // The same episode with that target active succeeds at once and goes on.
      sim.reset(seed, target, b.observation);
      const ho2::StepResult r = sim.step(b.action, b.observation, b.rewards);
      CHECK(r.success);
      CHECK_FALSE(r.terminated);
      CHECK(b.rewards[target] == 60.0f);
      ++found;
      break;
    }
  }
  CHECK(found == 3);
}
