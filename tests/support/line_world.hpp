#pragma once
// The world of the test simulators (tests/loader, tests/faults): a point on a line,
// one observation (its position), one action that moves it by a tenth of its value
// clipped to [-1, 1], one task "reach" rewarding -|x|, episodes cut at a step count.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "ho2/env_spec.hpp"

namespace ho2_test {

inline ho2::EnvSpec line_world_spec(int max_episode_steps) {
  ho2::EnvSpec spec;
  spec.groups = {{"proprio", 0, 1}};
  spec.observation_size = 1;
  spec.action_size = 1;
  spec.action_low = {-1.f};
  spec.action_high = {1.f};
  spec.task_names = {"reach"};
  spec.max_episode_steps = max_episode_steps;
  spec.control_dt = 0.1;
  return spec;
}

struct LineWorld {
  float x = 0;
  int t = 0;

  // The start position, from the episode's seed.
  float reset(std::uint64_t seed) {
    x = static_cast<float>(seed % 7) * 0.1f;
    t = 0;
    return x;
  }
  // One step; true when the episode's `max_steps` are used up.
  bool move(float action, int max_steps) {
    x += 0.1f * std::clamp(action, -1.f, 1.f);
    return ++t >= max_steps;
  }
  float reward() const { return -std::abs(x); }
};

}  // namespace ho2_test
