#pragma once
// The Gym MuJoCo locomotion tasks hopper, walker2d, halfcheetah and ant, as
// Gymnasium's v4 environments define them (docs/algorithm.md, "Gym tasks"): observation,
// frame skip, reward, healthy-state termination, reset noise; the models are
// ../models/{hopper,walker2d,halfcheetah,ant}.xml. One observation group
// "proprio" (the whole Gym observation), one task named after the body, actions in
// [-1, 1], 1000-step time limit. Layouts and reset noise: README "Gym locomotion".
#include <array>
#include <memory>

#include "ho2/abi.hpp"
#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"

namespace ho2::mujoco {

inline constexpr std::array<SettingSpec, 2> kGymSettings = {{
    {"contact_forces", SettingType::Bool, "false", 0, 0,
     "ant: observe the 14 x 6 external contact forces clip(cfrc_ext, -1, 1) (observation 27 -> 111) and "
     "charge 5e-4 * their squared sum (Ant-v4 use_contact_forces)",
     nullptr},
    {"velocity_scale", SettingType::Float, "1.0", 1e-3, 1e3,
     "gym tasks: factor on the observed joint velocities (after hopper's and walker2d's clip); 1 is "
     "Gymnasium's observation",
     nullptr},
}};

std::unique_ptr<Simulator> make_gym_hopper(const Settings& settings);
std::unique_ptr<Simulator> make_gym_walker2d(const Settings& settings);
std::unique_ptr<Simulator> make_gym_halfcheetah(const Settings& settings);
std::unique_ptr<Simulator> make_gym_ant(const Settings& settings);

}  // namespace ho2::mujoco
