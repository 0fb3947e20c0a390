// The bullet plugin's EnvSpec: sizes per HO2 paper Table 9 and the same groups, offsets,
// action sizes and bounds, task names, control step and time limit as the MuJoCo
// plugin's goto_targets (numbers from simulators/mujoco/README.md, hard-coded: the
// tests never link the MuJoCo plugin).
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bullet_test_support.hpp"

namespace {

struct ExpectedSpec {
  ho2::BulletBodyKind body;
  int proprio;
  int action;
};

constexpr ExpectedSpec kExpected[] = {
    {ho2::BulletBodyKind::Ball, 16, 2},  // Table 9: Proprioception (Ball) 16, Action Dim (Ball) 2
    {ho2::BulletBodyKind::Ant, 41, 8},   // Table 9: Proprioception (Ant) 41, Action Dim (Ant) 8
};

}  // namespace

TEST_CASE("bullet: spec matches paper Table 9 and the MuJoCo plugin's goto_targets") {
  for (const auto& e : kExpected) {
    const std::string body_name = bullet_test::name_of(e.body);
    CAPTURE(body_name);
    ho2::BulletGotoTargets sim(bullet_test::config_for(e.body));
    const ho2::EnvSpec& spec = sim.spec();
    REQUIRE(spec.groups.size() == 3);
    CHECK(spec.groups[0].name == "proprio");
    CHECK(spec.groups[0].offset == 0);
    CHECK(spec.groups[0].size == e.proprio);
    CHECK(spec.groups[1].name == "targets");
    CHECK(spec.groups[1].offset == e.proprio);
    CHECK(spec.groups[1].size == 9);  // Table 9: Target locations 9
    CHECK(spec.groups[2].name == "task");
    CHECK(spec.groups[2].offset == e.proprio + 9);
    CHECK(spec.groups[2].size == 3);  // Table 9: Task Index 3
    CHECK(spec.observation_size == e.proprio + 12);
    CHECK(spec.action_size == e.action);
    CHECK(spec.action_low == std::vector<float>(e.action, -1.0f));
    CHECK(spec.action_high == std::vector<float>(e.action, 1.0f));
    CHECK(spec.task_names == std::vector<std::string>{"target_0", "target_1", "target_2"});
    CHECK(spec.control_dt == doctest::Approx(0.05));
    CHECK(spec.max_episode_steps == 400);
  }
}

TEST_CASE("bullet: observation groups hold what the layout says right after reset") {
  for (const auto& e : kExpected) {
    const std::string body_name = bullet_test::name_of(e.body);
    CAPTURE(body_name);
    ho2::BulletGotoTargets sim(bullet_test::config_for(e.body));
    bullet_test::Buffers b(sim.spec());
    sim.reset(7, 2, b.observation);
    const int task = e.proprio + 9;
    CHECK(b.observation[task + 0] == 0.0f);
    CHECK(b.observation[task + 1] == 0.0f);
    CHECK(b.observation[task + 2] == 1.0f);
    // Target slot 3i+2 is "up": targets lie on the floor, below the torso.
    for (int i = 0; i < 3; ++i) CHECK(b.observation[e.proprio + 3 * i + 2] < 0.0f);
    // Accelerometer at rest reads +g up (MuJoCo convention, README "Frames").
    const int accel = e.body == ho2::BulletBodyKind::Ball ? 7 : 32;
    CHECK(b.observation[accel + 2] == doctest::Approx(9.81).epsilon(1e-6));
  }
}

TEST_CASE("bullet: ego-centric targets are the world offsets rotated into the heading frame") {
  ho2::BulletGotoTargets sim(bullet_test::config_for(ho2::BulletBodyKind::Ball));
  bullet_test::Buffers b(sim.spec());
  sim.reset(11, 0, b.observation);
  const auto& layout = sim.layout();
  // The ball's steer angle is the spawn yaw; slots 3, 4 are its sin and cos.
  const double s = b.observation[3];
  const double c = b.observation[4];
  CHECK(s == doctest::Approx(std::sin(layout.spawn_yaw)).epsilon(1e-6));
  CHECK(c == doctest::Approx(std::cos(layout.spawn_yaw)).epsilon(1e-6));
  for (int i = 0; i < 3; ++i) {
    const double dx = layout.targets[i].x - layout.spawn.x;
    const double dy = layout.targets[i].y - layout.spawn.y;
    CHECK(b.observation[16 + 3 * i] == doctest::Approx(c * dx + s * dy).epsilon(1e-4));
    CHECK(b.observation[16 + 3 * i + 1] == doctest::Approx(-s * dx + c * dy).epsilon(1e-4));
  }
}
