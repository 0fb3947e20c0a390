#pragma once
// goto_targets on MuJoCo: Ball, Ant or Quad in a walled room with three targets
// (HO2 paper, appendices A.1, B.4, Table 9). The task logic (layout sampling, ego-centric targets,
// +60 rewards, success) is ho2/tasks/goto_targets.hpp, shared with the other
// backends; this file adds the bodies. Proprio layouts: goto_targets_bodies.hpp
// and README "goto_targets observation layout".
#include <array>
#include <memory>

#include "ho2/abi.hpp"
#include "ho2/settings.hpp"
#include "ho2/tasks/goto_targets.hpp"
#include "ho2/simulator.hpp"

namespace ho2::mujoco {

// The room suits the ant's and quad's size (their legs span about 1.6 m).
inline constexpr GotoTargetsDefaults kMujocoGotoDefaults{"4.0", "0.5", "2.0", "0.5"};

inline constexpr std::array<SettingSpec, 3> kGotoBodySetting = {{
    {"body", SettingType::String, "\"ball\"", 0, 0, "goto_targets: the body that moves", "ball|ant|quad"},
    {"substeps", SettingType::Int, "5", 1, 1000,
     "goto_targets: physics steps of 0.01 s per control step, MuJoCo's frame skip (5: 0.05 s; named as in bullet)",
     nullptr},
    {"max_episode_steps", SettingType::Int, "400", 1, 1e6, "goto_targets: time limit in control steps (truncates)",
     nullptr},
}};

inline constexpr auto kGotoTargetsSettings =
    concat_setting_specs(kGotoBodySetting, goto_targets_setting_specs(kMujocoGotoDefaults));

std::unique_ptr<Simulator> make_goto_targets(const Settings& settings);

}  // namespace ho2::mujoco
