// Tests of the shared goto-targets task logic (ho2/tasks/goto_targets.hpp) and the
// action helpers (ho2/sim/action.hpp); pointmass is their first user.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "ho2/rng.hpp"
#include "ho2/sim/action.hpp"
#include "ho2/tasks/goto_targets.hpp"

namespace {

double distance(const ho2::PlanarPoint& a, const ho2::PlanarPoint& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace

TEST_CASE("goto settings: validation rejects unusable geometry") {
  ho2::GotoTargetsSettings s;
  CHECK_NOTHROW(ho2::validate_goto_targets_settings(s));
  auto bad = s;
  bad.min_spacing = 0.25;  // < sqrt(2) * 0.2: the spawn point could sit in a target square
  CHECK_THROWS_AS(ho2::validate_goto_targets_settings(bad), std::invalid_argument);
  bad = s;
  bad.min_spacing = 0.6;  // > 0.3 * 2 * (1.0 - 0.1) = 0.54: may not fit
  CHECK_THROWS_AS(ho2::validate_goto_targets_settings(bad), std::invalid_argument);
  bad = s;
  bad.wall_margin = 1.0;
  CHECK_THROWS_AS(ho2::validate_goto_targets_settings(bad), std::invalid_argument);
  bad = s;
  bad.target_half_size = 0.0;
  CHECK_THROWS_AS(ho2::validate_goto_targets_settings(bad), std::invalid_argument);
}

TEST_CASE("goto layout: inside the room, spaced, deterministic, varied") {
  ho2::GotoTargetsSettings s;
  s.min_spacing = 0.54;  // the tightest spacing validation allows
  ho2::validate_goto_targets_settings(s);
  const double half = s.room_half_size - s.wall_margin;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    ho2::Rng rng(seed);
    const auto layout = ho2::sample_goto_targets_layout(s, rng);
    std::vector<ho2::PlanarPoint> points = {layout.spawn, layout.targets[0], layout.targets[1], layout.targets[2]};
    for (std::size_t i = 0; i < points.size(); ++i) {
      REQUIRE(std::abs(points[i].x) <= half);
      REQUIRE(std::abs(points[i].y) <= half);
      for (std::size_t j = 0; j < i; ++j) REQUIRE(distance(points[i], points[j]) >= s.min_spacing);
    }
    REQUIRE(layout.spawn_yaw >= -std::numbers::pi);
    REQUIRE(layout.spawn_yaw < std::numbers::pi);
  }
  ho2::Rng a(7), b(7), c(8);
  const auto la = ho2::sample_goto_targets_layout(s, a);
  const auto lb = ho2::sample_goto_targets_layout(s, b);
  const auto lc = ho2::sample_goto_targets_layout(s, c);
  CHECK(la.spawn.x == lb.spawn.x);
  CHECK(la.targets[2].y == lb.targets[2].y);
  CHECK(la.spawn_yaw == lb.spawn_yaw);
  CHECK(la.spawn.x != lc.spawn.x);
}

TEST_CASE("goto observation: ego-centric targets rotate into the heading frame") {
  ho2::GotoTargetsLayout layout;
  layout.targets = {{{1.0, 0.0}, {0.0, 2.0}, {-1.0, -1.0}}};
  float out[ho2::kGotoTargetsObsSize];
  // Heading +90 degrees (facing +y): a target at +y is straight ahead, +x is to the right.
  ho2::write_egocentric_targets(layout, {0.0, 0.0, 0.5}, std::numbers::pi / 2, out);
  CHECK(out[0] == doctest::Approx(0.0).epsilon(1e-6));  // target 0 at +x: forward 0
  CHECK(out[1] == doctest::Approx(-1.0));               // ... and 1 m to the right
  CHECK(out[2] == doctest::Approx(-0.5));               // 0.5 m below the body
  CHECK(out[3] == doctest::Approx(2.0));                // target 1 at +y: 2 m ahead
  CHECK(out[4] == doctest::Approx(0.0).epsilon(1e-6));
  CHECK(out[6] == doctest::Approx(-1.0));  // target 2 at (-1, -1): 1 m behind
  CHECK(out[7] == doctest::Approx(1.0));   // ... and 1 m to the left
  // Offsets are relative to the body position.
  ho2::write_egocentric_targets(layout, {1.0, 0.0, 0.0}, 0.0, out);
  CHECK(out[0] == 0.0f);
  CHECK(out[1] == 0.0f);
  CHECK_THROWS_AS(ho2::write_egocentric_targets(layout, {0, 0, 0}, 0.0, std::span(out, 8)), std::invalid_argument);
}

TEST_CASE("goto reward: +60 per reached target, every task, active one reports success") {
  ho2::GotoTargetsLayout layout;
  layout.targets = {{{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}}};
  float rewards[3];
  const ho2::PlanarPoint far{0.5, 0.5};
  CHECK_FALSE(ho2::write_goto_rewards(layout, 0.2, std::span(&far, 1), 0, rewards));
  CHECK(rewards[0] == 0.0f);
  CHECK(rewards[1] == 0.0f);
  CHECK(rewards[2] == 0.0f);

  const ho2::PlanarPoint at_target1{1.15, -0.19};  // inside the square (half 0.2), not the disc
  CHECK_FALSE(ho2::write_goto_rewards(layout, 0.2, std::span(&at_target1, 1), 0, rewards));
  CHECK(rewards[1] == 60.0f);
  CHECK(rewards[0] == 0.0f);
  CHECK(ho2::write_goto_rewards(layout, 0.2, std::span(&at_target1, 1), 1, rewards));

  // Any of several body points counts ("part of its body", HO2 paper, B.4).
  const ho2::PlanarPoint feet[] = {{0.5, 0.5}, {0.05, 1.1}, {0.1, -0.1}};
  CHECK(ho2::write_goto_rewards(layout, 0.2, feet, 2, rewards));
  CHECK(rewards[0] == 60.0f);
  CHECK(rewards[1] == 0.0f);
  CHECK(rewards[2] == 60.0f);
  CHECK_THROWS_AS(ho2::write_goto_rewards(layout, 0.2, feet, 3, rewards), std::invalid_argument);
}

TEST_CASE("goto spec layout and task one-hot") {
  ho2::EnvSpec spec;
  ho2::set_goto_targets_layout(spec, 16);
  REQUIRE(spec.groups.size() == 3);
  CHECK(spec.groups[0].name == "proprio");
  CHECK(spec.groups[1].name == "targets");
  CHECK(spec.groups[1].offset == 16);
  CHECK(spec.groups[1].size == 9);
  CHECK(spec.groups[2].name == "task");
  CHECK(spec.groups[2].offset == 25);
  CHECK(spec.observation_size == 28);
  CHECK(spec.num_tasks() == 3);
  float one_hot[3];
  ho2::write_task_one_hot(2, one_hot);
  CHECK(one_hot[0] == 0.0f);
  CHECK(one_hot[2] == 1.0f);
  CHECK_THROWS_AS(ho2::write_task_one_hot(-1, one_hot), std::invalid_argument);
}

TEST_CASE("goto settings table and reading settings") {
  constexpr auto specs = ho2::goto_targets_setting_specs({"2.0", "0.3", "1.0", "0.2"});
  constexpr std::array<ho2::SettingSpec, 1> own = {{{"x", ho2::SettingType::Int, "1", 0, 9, "x", nullptr}}};
  constexpr auto all = ho2::concat_setting_specs(own, specs);
  static_assert(all.size() == 5);
  CHECK(std::string_view(all[1].name) == "room_half_size");
  CHECK(std::string_view(all[4].default_toml) == "0.2");

  ho2::Settings settings("simulator");
  settings.set("room_half_size", 2.0);
  settings.set("target_half_size", 0.3);
  settings.set("min_spacing", 1.0);
  settings.set("wall_margin", 0.2);
  const auto s = ho2::goto_targets_settings_from(settings);
  CHECK(s.room_half_size == 2.0);
  CHECK(s.wall_margin == 0.2);
  settings.set("min_spacing", 5.0);
  CHECK_THROWS_AS(ho2::goto_targets_settings_from(settings), std::invalid_argument);
}

TEST_CASE("action helpers: clipping, size check, finiteness, blow-up") {
  const float low[] = {-1.0f, 0.0f};
  const float high[] = {1.0f, 2.0f};
  const float inf = std::numeric_limits<float>::infinity();
  const float action[] = {std::numeric_limits<float>::quiet_NaN(), -inf};
  float out[2];
  ho2::clip_action(action, low, high, out);
  CHECK(out[0] == 0.0f);
  CHECK(out[1] == 0.0f);
  const float big[] = {3.0f, 1.5f};
  ho2::clip_action(big, low, high, out);
  CHECK(out[0] == 1.0f);
  CHECK(out[1] == 1.5f);
  CHECK_THROWS_AS(ho2::clip_action(std::span(big, 1), low, high, out), std::invalid_argument);

  CHECK(ho2::all_finite(std::span<const float>(big)));
  CHECK_FALSE(ho2::all_finite(std::span<const float>(action)));
  const double pos[] = {0.0, 1.0};
  const double vel_ok[] = {-5.0, 5.0};
  const double vel_fast[] = {0.0, 1e4};
  const double pos_nan[] = {std::nan(""), 0.0};
  CHECK_FALSE(ho2::physics_blew_up(pos, vel_ok, 100.0));
  CHECK(ho2::physics_blew_up(pos, vel_fast, 100.0));
  CHECK(ho2::physics_blew_up(pos_nan, vel_ok, 100.0));

  float obs[] = {1.0f, inf, std::nanf("")};
  float rewards[] = {60.0f, std::nanf("")};
  const auto result = ho2::blown_up_step(obs, rewards);
  CHECK(result.truncated);
  CHECK(result.blew_up);
  CHECK_FALSE(result.terminated);
  CHECK(obs[0] == 1.0f);
  CHECK(obs[1] == 0.0f);
  CHECK(obs[2] == 0.0f);
  CHECK(rewards[1] == 0.0f);
}
