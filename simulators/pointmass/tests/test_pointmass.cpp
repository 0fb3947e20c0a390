// Tests of the pointmass simulator: layout, determinism, a scripted policy that
// drives to the target, time limit, clipping, wrong sizes, finiteness, walls.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "ho2/rng.hpp"
#include "ho2/sim/action.hpp"
#include "pointmass.hpp"

namespace {

constexpr int kObs = ho2::kPointMassProprioSize + ho2::kGotoTargetsObsSize + ho2::kGotoTaskObsSize;

// Pushes along the ego-centric offset of the active target (the heading frame is
// the action frame), at full force until close, then proportionally.
std::array<float, 2> drive_to_target(const std::array<float, kObs>& obs, int task) {
  const float fwd = obs[ho2::kPointMassProprioSize + 3 * task];
  const float left = obs[ho2::kPointMassProprioSize + 3 * task + 1];
  const float gain = 4.0f;
  return {std::clamp(gain * fwd, -1.0f, 1.0f), std::clamp(gain * left, -1.0f, 1.0f)};
}

struct Episode {
  int steps = 0;
  ho2::StepResult last;
  std::array<float, 3> last_rewards{};
  float total_active_reward = 0.0f;
  int first_success = -1;  // step (1-based) of the first success, -1 if none
  int success_steps = 0;
};

template <class Policy>
Episode run_episode(ho2::PointMass& sim, std::uint64_t seed, int task, Policy&& policy) {
  std::array<float, kObs> obs{};
  std::array<float, 3> rewards{};
  sim.reset(seed, task, obs);
  Episode e;
  while (true) {
    const auto action = policy(obs);
    e.last = sim.step(action, obs, rewards);
    ++e.steps;
    e.last_rewards = rewards;
    e.total_active_reward += rewards[task];
    if (e.last.success) {
      if (e.first_success < 0) e.first_success = e.steps;
      ++e.success_steps;
    }
    if (e.last.terminated || e.last.truncated) return e;
  }
}

}  // namespace

TEST_CASE("pointmass: spec") {
  ho2::PointMass sim{ho2::PointMassConfig{}};
  const auto& spec = sim.spec();
  CHECK(spec.observation_size == 16);
  CHECK(spec.action_size == 2);
  CHECK(spec.action_low == std::vector<float>{-1.0f, -1.0f});
  CHECK(spec.action_high == std::vector<float>{1.0f, 1.0f});
  CHECK(spec.num_tasks() == 3);
  CHECK(spec.max_episode_steps == 100);
  CHECK(spec.control_dt == 0.1);
  REQUIRE(spec.group("proprio"));
  CHECK(spec.group("proprio")->size == 4);
  CHECK(spec.group("targets")->offset == 4);
  CHECK(spec.group("task")->offset == 13);
}

TEST_CASE("pointmass: reset observation") {
  ho2::PointMass sim{ho2::PointMassConfig{}};
  std::array<float, kObs> obs{};
  sim.reset(3, 1, obs);
  CHECK(obs[0] == 0.0f);  // at rest
  CHECK(obs[1] == 0.0f);
  CHECK(obs[2] * obs[2] + obs[3] * obs[3] == doctest::Approx(1.0));
  CHECK(obs[13] == 0.0f);
  CHECK(obs[14] == 1.0f);
  CHECK(obs[15] == 0.0f);
  // Targets lie on the floor at the body's height.
  CHECK(obs[6] == 0.0f);
  CHECK_THROWS_AS(sim.reset(3, 3, obs), std::invalid_argument);
  CHECK_THROWS_AS(sim.reset(3, 0, std::span(obs).first(15)), std::invalid_argument);
}

TEST_CASE("pointmass: bit-identical under the same seed, different across seeds") {
  ho2::PointMass a{ho2::PointMassConfig{}}, b{ho2::PointMassConfig{}};
  std::array<float, kObs> oa{}, ob{};
  std::array<float, 3> ra{}, rb{};
  ho2::Rng actions(11);
  a.reset(42, 2, oa);
  b.reset(42, 2, ob);
  REQUIRE(oa == ob);
  for (int t = 0; t < 100; ++t) {
    const std::array<float, 2> act = {static_cast<float>(2 * actions.uniform() - 1),
                                      static_cast<float>(2 * actions.uniform() - 1)};
    const auto sa = a.step(act, oa, ra);
    const auto sb = b.step(act, ob, rb);
    REQUIRE(oa == ob);
    REQUIRE(ra == rb);
    REQUIRE(sa.terminated == sb.terminated);
    REQUIRE(sa.truncated == sb.truncated);
    if (sa.terminated || sa.truncated) break;
  }
  b.reset(43, 2, ob);
  a.reset(42, 2, oa);
  CHECK(oa != ob);
}

TEST_CASE("pointmass: a scripted policy reaches every task's target, stays and is paid every step inside") {
  ho2::PointMass sim{ho2::PointMassConfig{}};
  int longest = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    for (int task = 0; task < 3; ++task) {
      const auto e = run_episode(sim, seed, task, [task](const auto& obs) { return drive_to_target(obs, task); });
      // Success never terminates: the episode runs to the time limit.
      REQUIRE_FALSE(e.last.terminated);
      REQUIRE(e.last.truncated);
      REQUIRE(e.steps == 100);
      REQUIRE(e.first_success > 0);
      REQUIRE(e.last.success);  // still inside at the end
      REQUIRE(e.last_rewards[task] == 60.0f);
      REQUIRE(e.total_active_reward == 60.0f * static_cast<float>(e.success_steps));
      REQUIRE(e.success_steps > 100 - e.first_success - 5);  // it stays once there
      longest = std::max(longest, e.first_success);
    }
  }
  MESSAGE("scripted policy: longest time to the target " << longest << " steps of 100");
  CHECK(longest < 50);
}

TEST_CASE("pointmass: standing still truncates at the time limit with no reward") {
  ho2::PointMassConfig config;
  config.max_episode_steps = 37;
  ho2::PointMass sim{config};
  const auto e = run_episode(sim, 5, 0, [](const auto&) { return std::array<float, 2>{0.0f, 0.0f}; });
  CHECK(e.steps == 37);
  CHECK(e.last.truncated);
  CHECK_FALSE(e.last.terminated);
  CHECK_FALSE(e.last.success);
  CHECK_FALSE(e.last.blew_up);
  CHECK(e.total_active_reward == 0.0f);
  // The episode is over: stepping again is an error, reset works.
  std::array<float, kObs> obs{};
  std::array<float, 3> rewards{};
  const std::array<float, 2> zero{};
  CHECK_THROWS_AS(sim.step(zero, obs, rewards), std::logic_error);
  sim.reset(5, 0, obs);
  CHECK_NOTHROW(sim.step(zero, obs, rewards));
}

TEST_CASE("pointmass: out-of-bounds actions act like clipped ones") {
  ho2::PointMass a{ho2::PointMassConfig{}}, b{ho2::PointMassConfig{}};
  std::array<float, kObs> oa{}, ob{};
  std::array<float, 3> ra{}, rb{};
  a.reset(9, 0, oa);
  b.reset(9, 0, ob);
  const std::array<float, 2> wild = {7.0f, -1e6f};
  const std::array<float, 2> clipped = {1.0f, -1.0f};
  for (int t = 0; t < 5; ++t) {
    a.step(wild, oa, ra);
    b.step(clipped, ob, rb);
    REQUIRE(oa == ob);
  }
  const std::array<float, 2> nan = {std::nanf(""), 0.5f};
  const std::array<float, 2> mid = {0.0f, 0.5f};
  a.step(nan, oa, ra);
  b.step(mid, ob, rb);
  CHECK(oa == ob);
}

TEST_CASE("pointmass: wrong-sized buffers throw std::invalid_argument") {
  ho2::PointMass sim{ho2::PointMassConfig{}};
  std::array<float, kObs> obs{};
  std::array<float, 3> rewards{};
  sim.reset(1, 0, obs);
  const std::array<float, 3> three{};
  const std::array<float, 1> one{};
  const std::array<float, 2> two{};
  CHECK_THROWS_AS(sim.step(three, obs, rewards), std::invalid_argument);
  CHECK_THROWS_AS(sim.step(one, obs, rewards), std::invalid_argument);
  CHECK_THROWS_AS(sim.step(std::span<const float>(), obs, rewards), std::invalid_argument);
  CHECK_THROWS_AS(sim.step(two, std::span(obs).first(10), rewards), std::invalid_argument);
  CHECK_THROWS_AS(sim.step(two, obs, std::span(rewards).first(2)), std::invalid_argument);
}

TEST_CASE("pointmass: walls hold the body inside the room, outputs stay finite") {
  ho2::PointMassConfig config;
  config.max_episode_steps = 1000;
  ho2::PointMass sim{config};
  std::array<float, kObs> obs{};
  std::array<float, 3> rewards{};
  ho2::Rng rng(3);
  int episodes = 0;
  sim.reset(0, 0, obs);
  for (int t = 0; t < 20000; ++t) {
    const std::array<float, 2> act = {static_cast<float>(20 * rng.uniform() - 10),
                                      static_cast<float>(20 * rng.uniform() - 10)};
    const auto r = sim.step(act, obs, rewards);
    REQUIRE(ho2::all_finite(obs));
    REQUIRE(ho2::all_finite(rewards));
    REQUIRE_FALSE(r.blew_up);
    // |velocity| <= terminal speed sqrt(2) * max_accel / damping.
    REQUIRE(std::hypot(obs[0], obs[1]) <= 1.4143f);
    // Targets stay within the room's diagonal of the body.
    for (int i = 0; i < 3; ++i) REQUIRE(std::hypot(obs[4 + 3 * i], obs[5 + 3 * i]) <= 2.0f * std::sqrt(2.0f) + 1e-5f);
    if (r.terminated || r.truncated) {
      ++episodes;
      sim.reset(static_cast<std::uint64_t>(episodes), episodes % 3, obs);
    }
  }
}

TEST_CASE("pointmass: settings are read and validated") {
  ho2::Settings s("simulator");
  s.set("task", std::string("goto_targets"));
  s.set("max_episode_steps", std::int64_t{50});
  s.set("control_dt", 0.05);
  s.set("max_accel", 2.0);
  s.set("damping", 4.0);
  s.set("room_half_size", 2.0);
  s.set("target_half_size", 0.25);
  s.set("min_spacing", 0.8);
  s.set("wall_margin", 0.2);
  ho2::PointMass sim{s};
  CHECK(sim.spec().max_episode_steps == 50);
  CHECK(sim.spec().control_dt == 0.05);
  s.set("task", std::string("stack"));
  CHECK_THROWS_AS(ho2::PointMass{s}, std::invalid_argument);
}

TEST_CASE("pointmass: throughput") {
  ho2::PointMass sim{ho2::PointMassConfig{}};
  std::array<float, kObs> obs{};
  std::array<float, 3> rewards{};
  ho2::Rng rng(1);
  const auto start = std::chrono::steady_clock::now();
  long steps = 0;
  int episodes = 0;
  int successes = 0;
  sim.reset(0, 0, obs);
  while (episodes < 20000) {
    const std::array<float, 2> act = {static_cast<float>(2 * rng.uniform() - 1),
                                      static_cast<float>(2 * rng.uniform() - 1)};
    const auto r = sim.step(act, obs, rewards);
    ++steps;
    if (r.terminated || r.truncated) {
      successes += r.success ? 1 : 0;
      ++episodes;
      sim.reset(static_cast<std::uint64_t>(episodes), episodes % 3, obs);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  MESSAGE("pointmass: " << steps / seconds << " steps/s, " << episodes / seconds
                        << " episodes/s (uniform random policy); random-policy success rate "
                        << static_cast<double>(successes) / episodes);
  CHECK(successes > 0);
}
