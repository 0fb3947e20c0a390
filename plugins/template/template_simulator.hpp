#pragma once
// Start here for a simulator: a point on a line that must reach the origin.
//
// State: position x in [-half_length, half_length] and velocity v. The action is one
// force command in [-1, 1] (clipped); it accelerates the point by max_accel * a
// against a linear drag -damping * v. The dynamics are integrated exactly over each
// control step, so no step size can make them unstable (and blew_up never occurs).
// The walls stop the point. Reward of the one task "reach_origin": -|x| / half_length
// per step. The episode terminates (success) once |x| and |v| are both below
// `tolerance`, and is truncated at `max_episode_steps`.
#include <array>
#include <cstdint>
#include <span>

#include "ho2/abi.hpp"
#include "ho2/env_spec.hpp"
#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"

namespace ho2 {

// Every setting the simulator reads: the loader validates a config against this
// table before the constructor runs, so the getters below cannot fail.
inline constexpr std::array<SettingSpec, 6> kTemplateSimulatorSettings = {{
    {"max_episode_steps", SettingType::Int, "200", 1.0, 1.0e6, "time limit in control steps (truncates)", nullptr},
    {"control_dt", SettingType::Float, "0.05", 1.0e-3, 1.0, "seconds of simulated time per control step", nullptr},
    {"max_accel", SettingType::Float, "2.0", 1.0e-3, 100.0, "acceleration (m/s^2) of a unit action", nullptr},
    {"damping", SettingType::Float, "1.0", 1.0e-3, 100.0, "linear drag rate (1/s)", nullptr},
    {"half_length", SettingType::Float, "1.0", 0.1, 100.0, "walls at +-half_length (m); starts lie inside", nullptr},
    {"tolerance", SettingType::Float, "0.05", 1.0e-4, 1.0,
     "success when |x| (m) and |v| (m/s) are both below it (terminates)", nullptr},
}};

class TemplateSimulator final : public Simulator {
 public:
  explicit TemplateSimulator(const Settings& settings);

  const EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed, int task, std::span<float> observation) override;
  StepResult step(std::span<const float> action, std::span<float> observation, std::span<float> rewards) override;

 private:
  void write_observation(std::span<float> observation) const;

  EnvSpec spec_;
  double max_accel_;
  double damping_;
  double half_length_;
  double tolerance_;
  double decay_;  // exp(-damping * dt): the velocity's decay over one step
  double x_ = 0.0;
  double v_ = 0.0;
  int steps_ = 0;
};

}  // namespace ho2
