// stacking through the Simulator interface: the spec (Tables 5-6), the observation
// history, the virtual walls, the finger-speed integration, the random cube layout
// and determinism under reset(seed).
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "ho2/rng.hpp"
#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"
#include "tasks/stacking.hpp"
#include "tasks/stacking_layout.hpp"
#include "mujoco_test_settings.hpp"

using doctest::Approx;

namespace {

constexpr int kFrame = 33;
constexpr int kJointPos = 0, kHandTics = 12, kForce = 14, kGrasp = 20, kTcp = 21, kTcpQuat = 24, kCommand = 28;
constexpr int kObjects = 99;

ho2::Settings stacking_settings() {
  return mujoco_settings({"task=stacking"});
}

struct Episode {
  std::unique_ptr<ho2::Simulator> sim = ho2::mujoco::make_stacking(stacking_settings());
  std::vector<float> obs = std::vector<float>(sim->spec().observation_size);
  std::vector<float> rewards = std::vector<float>(sim->spec().num_tasks());
  ho2::StepResult step(std::array<float, 5> action) { return sim->step(action, obs, rewards); }
};

}  // namespace

TEST_CASE("stacking spec follows Tables 5 and 6") {
  Episode e;
  const ho2::EnvSpec& spec = e.sim->spec();
  CHECK(spec.observation_size == 120);
  REQUIRE(spec.groups.size() == 2);
  CHECK(spec.groups[0].name == "proprio");
  CHECK(spec.groups[0].offset == 0);
  CHECK(spec.groups[0].size == 99);
  CHECK(spec.groups[1].name == "objects");
  CHECK(spec.groups[1].offset == 99);
  CHECK(spec.groups[1].size == 21);
  CHECK(spec.action_size == 5);
  const std::array<float, 5> high = {0.07f, 0.07f, 0.07f, 1.0f, 255.0f};
  for (int i = 0; i < 5; ++i) {
    CHECK(spec.action_high[i] == high[i]);
    CHECK(spec.action_low[i] == -high[i]);
  }
  const std::vector<std::string> tasks = {"reach", "grasp", "lift", "place_wide", "place_narrow", "stack",
                                          "stack_and_leave"};
  CHECK(spec.task_names == tasks);
  CHECK(spec.max_episode_steps == 600);
  CHECK(spec.control_dt == Approx(0.05));
}

TEST_CASE("reset fills the history with the first observation, steps shift it") {
  Episode e;
  e.sim->reset(3, 0, e.obs);
  for (int h = 1; h < 3; ++h)
    for (int i = 0; i < kFrame; ++i) CHECK(e.obs[h * kFrame + i] == e.obs[i]);
  // At rest: gripper open, no grasp, the hand's weight on the wrist sensor, TCP
  // pointing down (identity orientation), no command yet.
  CHECK(e.obs[kHandTics] == Approx(0.0).epsilon(1e-3));
  CHECK(e.obs[kGrasp] == 0.0f);
  CHECK(e.obs[kForce + 2] == Approx(0.5 * 9.81).epsilon(0.02));
  CHECK(e.obs[kTcpQuat] == Approx(1.0));
  CHECK(e.obs[kCommand + 4] == 0.0f);
  std::vector<float> first(e.obs.begin(), e.obs.begin() + kFrame);
  e.step({0.05f, 0.0f, 0.0f, 0.5f, 100.0f});
  std::vector<float> second(e.obs.begin(), e.obs.begin() + kFrame);
  CHECK(e.obs[kCommand] == 0.05f);
  CHECK(e.obs[kCommand + 3] == 0.5f);
  CHECK(e.obs[kCommand + 4] == 100.0f);
  for (int i = 0; i < kFrame; ++i) {
    CHECK(e.obs[kFrame + i] == first[i]);
    CHECK(e.obs[2 * kFrame + i] == first[i]);
  }
  e.step({0.0f, 0.0f, 0.0f, 0.0f, 0.0f});
  for (int i = 0; i < kFrame; ++i) {
    CHECK(e.obs[kFrame + i] == second[i]);
    CHECK(e.obs[2 * kFrame + i] == first[i]);
  }
  // The joint positions are the TCP's coordinates (the gantry's slides are the world axes).
  for (int k = 0; k < 3; ++k) CHECK(e.obs[kJointPos + k] == Approx(e.obs[kTcp + k]).epsilon(1e-4));
}

TEST_CASE("the velocity command is tracked and the virtual walls hold the TCP") {
  Episode e;
  e.sim->reset(5, 0, e.obs);
  const float x0 = e.obs[kTcp];
  for (int t = 0; t < 10; ++t) e.step({0.07f, 0.0f, 0.0f, 0.0f, 0.0f});
  CHECK(e.obs[kTcp] - x0 == Approx(0.07 * 0.5).epsilon(0.05));  // 10 steps of 0.05 s
  for (int t = 0; t < 80; ++t) e.step({0.07f, -0.07f, 0.07f, 1.0f, 0.0f});
  CHECK(e.obs[kTcp] <= 0.1001f);
  CHECK(e.obs[kTcp] >= 0.099f);
  CHECK(e.obs[kTcp + 1] >= -0.1001f);
  CHECK(e.obs[kTcp + 2] <= 0.2501f);
  CHECK(e.obs[kJointPos + 3] <= 3.0001f);
  for (int t = 0; t < 120; ++t) e.step({-0.07f, 0.07f, -0.07f, -1.0f, 0.0f});
  CHECK(e.obs[kTcp] >= -0.1001f);
  CHECK(e.obs[kTcp + 1] <= 0.1001f);
  CHECK(e.obs[kTcp + 2] >= 0.0229f);
  CHECK(e.obs[kJointPos + 3] >= -3.0001f);
}

TEST_CASE("finger speed integrates into the hand position (tics)") {
  Episode e;
  e.sim->reset(7, 0, e.obs);
  for (int t = 0; t < 10; ++t) e.step({0.0f, 0.0f, 0.0f, 0.0f, 255.0f});  // 0.5 s: half closed
  CHECK(e.obs[kHandTics] == Approx(127.5).epsilon(0.05));
  for (int t = 0; t < 20; ++t) e.step({0.0f, 0.0f, 0.0f, 0.0f, 255.0f});  // fully closed, held there
  CHECK(e.obs[kHandTics] == Approx(255.0).epsilon(0.02));
  CHECK(e.obs[kGrasp] == 0.0f);  // nothing between the pads
  for (int t = 0; t < 30; ++t) e.step({0.0f, 0.0f, 0.0f, 0.0f, -255.0f});
  CHECK(e.obs[kHandTics] == Approx(0.0).epsilon(1.0));
}

TEST_CASE("cubes start at random, non-overlapping, resting poses inside the basket") {
  Episode e;
  std::vector<float> first_layout;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    e.sim->reset(seed, 0, e.obs);
    std::array<std::array<float, 2>, 3> xy{};
    for (int c = 0; c < 3; ++c) {
      const float* cube = e.obs.data() + kObjects + 7 * c;
      xy[c] = {cube[0], cube[1]};
      CHECK(std::abs(cube[0]) < 0.1 - 0.025 * std::sqrt(2.0));
      CHECK(std::abs(cube[1]) < 0.1 - 0.025 * std::sqrt(2.0));
      CHECK(cube[2] == Approx(0.025).epsilon(1e-3));
      CHECK(std::hypot(cube[3], cube[6]) == Approx(1.0).epsilon(1e-5));  // yaw only
    }
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        CHECK(std::hypot(xy[a][0] - xy[b][0], xy[a][1] - xy[b][1]) > 0.05 * std::sqrt(2.0));
    if (seed == 0) first_layout.assign(e.obs.begin() + kObjects, e.obs.end());
    else CHECK(!std::equal(first_layout.begin(), first_layout.end(), e.obs.begin() + kObjects));
  }
}

TEST_CASE("place_cubes keeps its clearances for any generator state") {
  ho2::Rng rng(11);
  const ho2::mujoco::BasketLayout layout;
  const double radius = layout.cube_half_edge * std::numbers::sqrt2;
  std::array<ho2::mujoco::CubePlacement, 3> cubes;
  for (int k = 0; k < 2000; ++k) {
    ho2::mujoco::place_cubes(rng, layout, cubes);
    for (std::size_t a = 0; a < cubes.size(); ++a) {
      CHECK(std::abs(cubes[a].x) + radius + layout.clearance <= layout.inner_half_width + 1e-12);
      CHECK(std::abs(cubes[a].y) + radius + layout.clearance <= layout.inner_half_width + 1e-12);
      CHECK(cubes[a].yaw >= 0.0);
      CHECK(cubes[a].yaw < 0.5 * std::numbers::pi);
      for (std::size_t b = a + 1; b < cubes.size(); ++b)
        CHECK(std::hypot(cubes[a].x - cubes[b].x, cubes[a].y - cubes[b].y) >= 2.0 * radius + layout.clearance);
    }
  }
}

TEST_CASE("reset(seed) is deterministic bit for bit and works after the time limit") {
  Episode a, b;
  a.sim->reset(42, 2, a.obs);
  b.sim->reset(42, 2, b.obs);
  CHECK(a.obs == b.obs);
  ho2::Rng rng(9);
  int steps = 0;
  bool truncated = false;
  while (!truncated) {
    std::array<float, 5> action;
    for (float& x : action) x = static_cast<float>(600.0 * (rng.uniform() - 0.5));  // far out of bounds
    const ho2::StepResult ra = a.step(action);
    const ho2::StepResult rb = b.step(action);
    REQUIRE(a.obs == b.obs);
    REQUIRE(a.rewards == b.rewards);
    CHECK(!ra.terminated);
    CHECK(!ra.blew_up);
    CHECK(ra.truncated == rb.truncated);
    for (float v : a.obs) REQUIRE(std::isfinite(v));
    truncated = ra.truncated;
    ++steps;
  }
  CHECK(steps == 600);
  a.sim->reset(42, 2, a.obs);
  b.sim->reset(42, 0, b.obs);
  CHECK(a.obs == b.obs);
  CHECK(!a.step({0.0f, 0.0f, 0.0f, 0.0f, 0.0f}).truncated);
}

TEST_CASE("a wrong-sized action is rejected") {
  Episode e;
  e.sim->reset(1, 0, e.obs);
  std::vector<float> short_action(4, 0.0f);
  CHECK_THROWS_AS(e.sim->step(short_action, e.obs, e.rewards), std::invalid_argument);
}
