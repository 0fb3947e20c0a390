// The Simulator contract on both bodies: determinism under reset(seed), finite
// outputs under extreme random actions, clipping, wrong sizes, the time limit, and
// reset after an episode ended.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <stdexcept>
#include <vector>

#include "bullet_test_support.hpp"
#include "ho2/sim/action.hpp"

namespace {

using bullet_test::Buffers;

constexpr ho2::BulletBodyKind kBodies[] = {ho2::BulletBodyKind::Ball, ho2::BulletBodyKind::Ant};

// Observations and rewards of `steps` steps under random actions from `action_seed`,
// starting a new episode (seed + 1) whenever one ends.
std::vector<float> trace(ho2::BulletGotoTargets& sim, std::uint64_t seed, std::uint64_t action_seed, int steps) {
  Buffers b(sim.spec());
  ho2::Rng rng(action_seed);
  std::vector<float> out;
  sim.reset(seed, 1, b.observation);
  out.insert(out.end(), b.observation.begin(), b.observation.end());
  for (int t = 0; t < steps; ++t) {
    bullet_test::random_action(rng, 1.0f, b.action);
    const ho2::StepResult r = sim.step(b.action, b.observation, b.rewards);
    out.insert(out.end(), b.observation.begin(), b.observation.end());
    out.insert(out.end(), b.rewards.begin(), b.rewards.end());
    if (r.terminated || r.truncated) sim.reset(++seed, 1, b.observation);
  }
  return out;
}

bool bit_identical(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

TEST_CASE("bullet: reset(seed) is bit-reproducible, across instances and on one instance") {
  for (const auto body : kBodies) {
    const std::string body_name = bullet_test::name_of(body);
    CAPTURE(body_name);
    ho2::BulletGotoTargets a(bullet_test::config_for(body));
    ho2::BulletGotoTargets b(bullet_test::config_for(body));
    const std::vector<float> first = trace(a, 42, 5, 450);  // crosses the 400-step time limit
    CHECK(bit_identical(first, trace(b, 42, 5, 450)));
    CHECK(bit_identical(first, trace(a, 42, 5, 450)));  // a fresh world per episode: no leftovers
    CHECK_FALSE(bit_identical(first, trace(a, 43, 5, 450)));
  }
}

TEST_CASE("bullet: outputs stay finite under extreme random actions") {
  for (const auto body : kBodies) {
    const std::string body_name = bullet_test::name_of(body);
    CAPTURE(body_name);
    ho2::BulletGotoTargets sim(bullet_test::config_for(body));
    Buffers b(sim.spec());
    ho2::Rng rng(3);
    std::uint64_t seed = 100;
    sim.reset(seed, 0, b.observation);
    int blow_ups = 0;
    for (int t = 0; t < 3000; ++t) {
      bullet_test::random_action(rng, 1.0e6f, b.action);  // far outside the bounds: clipped
      const ho2::StepResult r = sim.step(b.action, b.observation, b.rewards);
      REQUIRE(ho2::all_finite(b.observation));
      REQUIRE(ho2::all_finite(b.rewards));
      blow_ups += r.blew_up;
      if (r.terminated || r.truncated) sim.reset(++seed, 0, b.observation);
    }
    CHECK(blow_ups == 0);
  }
}

TEST_CASE("bullet: actions are clipped into [-1, 1], NaN to the middle") {
  for (const auto body : kBodies) {
    const std::string body_name = bullet_test::name_of(body);
    CAPTURE(body_name);
    ho2::BulletGotoTargets big(bullet_test::config_for(body));
    ho2::BulletGotoTargets unit(bullet_test::config_for(body));
    Buffers bb(big.spec());
    Buffers ub(unit.spec());
    big.reset(9, 0, bb.observation);
    unit.reset(9, 0, ub.observation);
    for (int t = 0; t < 20; ++t) {
      for (std::size_t i = 0; i < bb.action.size(); ++i) {
        const bool positive = (t + i) % 2 == 0;
        bb.action[i] = positive ? 50.0f : -std::numeric_limits<float>::infinity();
        ub.action[i] = positive ? 1.0f : -1.0f;
      }
      if (t == 10) {
        bb.action[0] = std::numeric_limits<float>::quiet_NaN();
        ub.action[0] = 0.0f;
      }
      big.step(bb.action, bb.observation, bb.rewards);
      unit.step(ub.action, ub.observation, ub.rewards);
      REQUIRE(bit_identical(bb.observation, ub.observation));
    }
  }
}

TEST_CASE("bullet: wrong sizes and stepping without an episode are errors") {
  for (const auto body : kBodies) {
    const std::string body_name = bullet_test::name_of(body);
    CAPTURE(body_name);
    ho2::BulletGotoTargets sim(bullet_test::config_for(body));
    Buffers b(sim.spec());
    CHECK_THROWS_AS(sim.step(b.action, b.observation, b.rewards), std::logic_error);
    sim.reset(1, 0, b.observation);
    std::vector<float> too_long(b.action.size() + 1, 0.0f);
    std::vector<float> too_short(b.action.size() - 1, 0.0f);
    CHECK_THROWS_AS(sim.step(too_long, b.observation, b.rewards), std::invalid_argument);
    CHECK_THROWS_AS(sim.step(too_short, b.observation, b.rewards), std::invalid_argument);
    std::vector<float> small_obs(b.observation.size() - 1);
    CHECK_THROWS_AS(sim.reset(1, 0, small_obs), std::invalid_argument);
    CHECK_THROWS_AS(sim.reset(1, 3, b.observation), std::invalid_argument);
    CHECK_THROWS_AS(sim.reset(1, -1, b.observation), std::invalid_argument);
  }
}

TEST_CASE("bullet: the time limit truncates without terminating, then reset starts over") {
  for (const auto body : kBodies) {
    const std::string body_name = bullet_test::name_of(body);
    CAPTURE(body_name);
    auto config = bullet_test::config_for(body);
    // Targets 2.1 m from the spawn: beyond the ant's feet (1.06 m) plus a square's
    // half diagonal (0.71 m), so a body resting at its spawn point reaches none.
    config.geometry.min_spacing = 2.1;
    ho2::BulletGotoTargets sim(config);
    Buffers b(sim.spec());
    sim.reset(21, 0, b.observation);
    std::fill(b.action.begin(), b.action.end(), 0.0f);
    ho2::StepResult r;
    int steps = 0;
    while (!(r.terminated || r.truncated)) {
      r = sim.step(b.action, b.observation, b.rewards);
      ++steps;
      CHECK(b.rewards == std::vector<float>(3, 0.0f));
    }
    CHECK(steps == 400);
    CHECK(r.truncated);
    CHECK_FALSE(r.terminated);
    CHECK_FALSE(r.blew_up);
    CHECK_FALSE(r.success);
    CHECK_THROWS_AS(sim.step(b.action, b.observation, b.rewards), std::logic_error);
    sim.reset(22, 1, b.observation);
    CHECK_NOTHROW(sim.step(b.action, b.observation, b.rewards));
  }
}

TEST_CASE("bullet: invalid settings are rejected") {
  auto c = bullet_test::config_for(ho2::BulletBodyKind::Ball);
  c.scene.substeps = 0;
  CHECK_THROWS_AS(ho2::BulletGotoTargets{c}, std::invalid_argument);
  c = bullet_test::config_for(ho2::BulletBodyKind::Ball);
  c.geometry.target_half_size = 2.0;  // the spawn could lie inside a target square
  CHECK_THROWS_AS(ho2::BulletGotoTargets{c}, std::invalid_argument);
}
