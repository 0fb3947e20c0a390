#pragma once
// Shared by the bullet plugin's tests: building the simulator per body and running
// steps with a policy.
#include <cstdint>
#include <string>
#include <vector>

#include "bullet_goto_targets.hpp"
#include "ho2/rng.hpp"

namespace bullet_test {

inline ho2::BulletGotoTargetsConfig config_for(ho2::BulletBodyKind body) {
  ho2::BulletGotoTargetsConfig c;
  c.scene.body = body;
  c.geometry = {4.0, 0.5, 1.5, 0.5};  // the plugin's defaults (bullet_plugin.cpp)
  return c;
}

inline std::string name_of(ho2::BulletBodyKind body) { return body == ho2::BulletBodyKind::Ball ? "ball" : "ant"; }

// Buffers sized for one simulator.
struct Buffers {
  explicit Buffers(const ho2::EnvSpec& spec)
      : observation(spec.observation_size), rewards(spec.num_tasks()), action(spec.action_size) {}
  std::vector<float> observation;
  std::vector<float> rewards;
  std::vector<float> action;
};

// Uniform action in [-scale, scale]^n.
inline void random_action(ho2::Rng& rng, float scale, std::vector<float>& action) {
  for (float& a : action) a = static_cast<float>(scale * (2.0 * rng.uniform() - 1.0));
}

}  // namespace bullet_test
