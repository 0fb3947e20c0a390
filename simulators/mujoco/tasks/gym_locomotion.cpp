#include "gym_locomotion.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "../mujoco_task.hpp"
#include "gym_terms.hpp"

namespace ho2::mujoco {
namespace {

enum class GymBody { Hopper, Walker2d, HalfCheetah, Ant };

// Gymnasium's reset noise: hopper and walker2d draw qpos and qvel offsets uniform in
// [-s, s]; halfcheetah and ant draw qpos offsets uniform in [-s, s] and qvel offsets
// s * N(0, 1).
enum class ResetNoise { Uniform, UniformPositionsNormalVelocities };

struct GymBodyTraits {
  GymBody body;
  const char* name;  // the task's name and its single task_name
  const char* model_file;
  int frame_skip;
  int observation_size;  // without contact forces
  int unobserved_qpos;   // leading qpos entries (root x, or x and y) left out of the observation
  double velocity_clip;  // observed qvel clipped to +-this; 0: not clipped
  double healthy_reward;
  double ctrl_cost_weight;
  ResetNoise noise;
  double noise_scale;
};

// Gymnasium v4 defaults (Hopper-v4, Walker2d-v4, HalfCheetah-v4, Ant-v4).
constexpr GymBodyTraits kHopper{GymBody::Hopper, "hopper", "hopper.xml", 4, 11, 1, 10.0, 1.0, 1e-3,
                                ResetNoise::Uniform, 5e-3};
constexpr GymBodyTraits kWalker2d{GymBody::Walker2d, "walker2d", "walker2d.xml", 4, 17, 1, 10.0, 1.0, 1e-3,
                                  ResetNoise::Uniform, 5e-3};
constexpr GymBodyTraits kHalfCheetah{GymBody::HalfCheetah, "halfcheetah", "halfcheetah.xml", 5, 17, 1, 0.0, 0.0, 0.1,
                                     ResetNoise::UniformPositionsNormalVelocities, 0.1};
constexpr GymBodyTraits kAnt{GymBody::Ant, "ant", "ant.xml", 5, 27, 2, 0.0, 1.0, 0.5,
                             ResetNoise::UniformPositionsNormalVelocities, 0.1};

constexpr double kAntContactCostWeight = 5e-4;
constexpr int kGymTimeLimit = 1000;

class GymLocomotionTask final : public MujocoTask {
 public:
  GymLocomotionTask(const Settings& settings, const GymBodyTraits& traits)
      : MujocoTask(settings, {.model_file = traits.model_file,
                              .frame_skip = traits.frame_skip,
                              .max_episode_steps = kGymTimeLimit}),
        traits_(traits),
        contact_forces_(traits.body == GymBody::Ant && settings.get_bool("contact_forces")),
        velocity_scale_(settings.get_float("velocity_scale")) {
    const mjModel& m = model();
    if (m.nq - traits_.unobserved_qpos + m.nv != traits_.observation_size)
      throw std::runtime_error(std::string("mujoco: model ") + traits_.model_file + " does not have the " +
                               traits_.name + " joints (observation size " +
                               std::to_string(m.nq - traits_.unobserved_qpos + m.nv) + ", expected " +
                               std::to_string(traits_.observation_size) + ")");
    EnvSpec spec;
    spec.observation_size = traits_.observation_size + (contact_forces_ ? 6 * m.nbody : 0);
    spec.groups = {{"proprio", 0, spec.observation_size}};
    spec.action_size = m.nu;
    spec.task_names = {traits_.name};
    set_spec(std::move(spec));
  }

 private:
  void start_episode(Rng& rng) override {
    mjData& d = mutable_data();
    const mjModel& m = model();
    const double s = traits_.noise_scale;
    for (int i = 0; i < m.nq; ++i) d.qpos[i] += s * (2.0 * rng.uniform() - 1.0);
    for (int i = 0; i < m.nv; ++i)
      d.qvel[i] += traits_.noise == ResetNoise::Uniform ? s * (2.0 * rng.uniform() - 1.0) : s * rng.normal();
    // Gymnasium leaves the ant's noisy root quaternion unnormalised in the first
    // observation (MuJoCo normalises it at the first step); it is normalised here.
    if (traits_.body == GymBody::Ant) mju_normalize4(d.qpos + 3);
  }

  void write_action(std::span<const float> clipped) override {
    // The root's x before the physics steps, for the forward velocity.
    x_before_ = data().qpos[0];
    MujocoTask::write_action(clipped);
  }

  void write_observation(std::span<float> observation) const override {
    const mjModel& m = model();
    const mjData& d = data();
    auto out = observation.begin();
    for (int i = traits_.unobserved_qpos; i < m.nq; ++i) *out++ = static_cast<float>(d.qpos[i]);
    for (int i = 0; i < m.nv; ++i) {
      const double v = d.qvel[i];
      const double clipped =
          traits_.velocity_clip > 0.0 ? std::clamp(v, -traits_.velocity_clip, traits_.velocity_clip) : v;
      *out++ = static_cast<float>(velocity_scale_ * clipped);
    }
    if (contact_forces_)
      for (int i = 0; i < 6 * m.nbody; ++i) *out++ = static_cast<float>(clipped_contact_force(d.cfrc_ext[i]));
  }

  TaskOutcome evaluate(std::span<float> rewards) const override {
    const mjModel& m = model();
    const mjData& d = data();
    const double x_velocity = (d.qpos[0] - x_before_) / control_dt();
    double reward = x_velocity + traits_.healthy_reward -
                    control_cost({d.ctrl, static_cast<std::size_t>(m.nu)}, traits_.ctrl_cost_weight);
    if (contact_forces_)
      reward -= contact_cost({d.cfrc_ext, static_cast<std::size_t>(6 * m.nbody)}, kAntContactCostWeight);
    rewards[0] = static_cast<float>(reward);
    return {.terminated = !healthy(), .success = false};
  }

  bool healthy() const {
    const mjModel& m = model();
    const mjData& d = data();
    const std::span<const double> qpos(d.qpos, static_cast<std::size_t>(m.nq));
    const std::span<const double> qvel(d.qvel, static_cast<std::size_t>(m.nv));
    switch (traits_.body) {
      case GymBody::Hopper: return hopper_is_healthy(qpos, qvel);
      case GymBody::Walker2d: return walker2d_is_healthy(qpos);
      case GymBody::HalfCheetah: return true;  // HalfCheetah-v4 never terminates
      case GymBody::Ant: return ant_is_healthy(qpos, qvel);
    }
    return true;
  }

  const GymBodyTraits& traits_;
  bool contact_forces_;
  double velocity_scale_;
  double x_before_ = 0.0;
};

}  // namespace

std::unique_ptr<Simulator> make_gym_hopper(const Settings& settings) {
  return std::make_unique<GymLocomotionTask>(settings, kHopper);
}
std::unique_ptr<Simulator> make_gym_walker2d(const Settings& settings) {
  return std::make_unique<GymLocomotionTask>(settings, kWalker2d);
}
std::unique_ptr<Simulator> make_gym_halfcheetah(const Settings& settings) {
  return std::make_unique<GymLocomotionTask>(settings, kHalfCheetah);
}
std::unique_ptr<Simulator> make_gym_ant(const Settings& settings) {
  return std::make_unique<GymLocomotionTask>(settings, kAnt);
}

}  // namespace ho2::mujoco
