#pragma once
// goto_targets on Bullet 3.24 (HO2 paper, appendices A.1, B.4, Table 9): the Ball or the Ant goes to
// the one of three targets that the task index selects. Observation groups, sizes,
// slot meanings, action semantics, reward and success are those of the MuJoCo
// plugin (simulators/mujoco/README.md), with the backend-independent part shared
// through ho2/tasks/goto_targets.hpp, so a policy config runs on either backend by
// changing the simulator plugin's name.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "bullet_scene.hpp"
#include "ho2/env_spec.hpp"
#include "ho2/settings.hpp"
#include "ho2/tasks/goto_targets.hpp"
#include "ho2/simulator.hpp"

namespace ho2 {

struct BulletGotoTargetsConfig {
  BulletSceneConfig scene;
  GotoTargetsSettings geometry;
  int max_episode_steps = 400;  // 20 s at the default control step of 0.05 s
};

// Reads the settings declared in bullet_plugin.cpp and validates them
// (std::invalid_argument).
BulletGotoTargetsConfig bullet_goto_targets_config_from(const Settings& settings);

class BulletGotoTargets final : public Simulator {
 public:
  explicit BulletGotoTargets(const BulletGotoTargetsConfig& config);
  explicit BulletGotoTargets(const Settings& settings);

  const EnvSpec& spec() const override { return spec_; }
  // Builds a fresh Bullet world for the episode (see bullet_scene.hpp).
  void reset(std::uint64_t seed, int task, std::span<float> observation) override;
  // Throws std::logic_error when no episode is running (before the first reset or
  // after the episode ended).
  StepResult step(std::span<const float> action, std::span<float> observation,
                  std::span<float> rewards) override;

  // The running episode's world (tests and the benchmark look inside).
  const BulletScene& scene() const { return *scene_; }
  const GotoTargetsLayout& layout() const { return layout_; }

 private:
  static constexpr int kMaxActionSize = 8;
  static constexpr int kMaxReachPoints = 5;

  void write_observation(std::span<float> observation) const;

  BulletGotoTargetsConfig config_;
  EnvSpec spec_;
  int proprio_size_ = 0;
  std::optional<BulletScene> scene_;
  GotoTargetsLayout layout_;
  std::array<float, kMaxActionSize> clipped_{};
  std::array<PlanarPoint, kMaxReachPoints> reach_points_{};
  std::vector<float> last_observation_;  // the last valid one, reported on a blow-up
  int task_ = 0;
  int steps_ = 0;
  bool running_ = false;
};

}  // namespace ho2
