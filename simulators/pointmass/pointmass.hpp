#pragma once
// A point mass on a plane that must reach one of three targets (the HO2 paper's "go
// to one of 3 targets" task, A.1 / B.4, with the simplest possible body). Pure C++, no
// physics engine: the damped dynamics are integrated exactly, so nothing can blow
// up and thousands of episodes run per second.
//
// Dynamics (per control step of length dt, action a clipped into [-1, 1]^2):
//   the action is a force command in the body's heading frame (forward, left);
//   world acceleration  = max_accel * R(yaw) a - damping * v,
// integrated in closed form over dt (v relaxes to the terminal velocity
// u = max_accel * R(yaw) a / damping with rate `damping`). The heading is drawn at
// spawn and stays fixed for the episode, so an ego-centric target offset is directly
// the direction to push. Walls are inelastic: a body that reaches a wall stops
// there and loses the velocity component into it.
//
// Observation (16 floats): "proprio" 4 = velocity in the heading frame (forward,
// left; m/s), cos(yaw), sin(yaw) (no position); "targets" 9; "task" 3 (see
// ho2/tasks/goto_targets.hpp).
#include <array>
#include <cstdint>
#include <span>

#include "ho2/env_spec.hpp"
#include "ho2/settings.hpp"
#include "ho2/tasks/goto_targets.hpp"
#include "ho2/simulator.hpp"

namespace ho2 {

inline constexpr int kPointMassProprioSize = 4;
inline constexpr int kPointMassActionSize = 2;

struct PointMassConfig {
  GotoTargetsSettings geometry;
  int max_episode_steps = 100;  // time limit in control steps
  double control_dt = 0.1;      // seconds per step
  double max_accel = 5.0;       // m/s^2 commanded by a unit action component
  double damping = 5.0;         // 1/s; terminal speed per axis = max_accel / damping
};

// Reads the settings declared in pointmass_plugin.cpp and validates them
// (std::invalid_argument).
PointMassConfig pointmass_config_from(const Settings& settings);

class PointMass final : public Simulator {
 public:
  explicit PointMass(const PointMassConfig& config);
  explicit PointMass(const Settings& settings);

  const EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed, int task, std::span<float> observation) override;
  // Throws std::logic_error when no episode is running (before the first reset or
  // after the episode ended).
  StepResult step(std::span<const float> action, std::span<float> observation,
                  std::span<float> rewards) override;

 private:
  void write_observation(std::span<float> observation) const;

  PointMassConfig config_;
  EnvSpec spec_;
  double decay_ = 0.0;  // exp(-damping * dt)
  GotoTargetsLayout layout_;
  std::array<double, 2> position_{};  // world frame (m)
  std::array<double, 2> velocity_{};  // world frame (m/s)
  double yaw_ = 0.0;
  int task_ = 0;
  int steps_ = 0;
  bool running_ = false;
};

}  // namespace ho2
