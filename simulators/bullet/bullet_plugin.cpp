// Registers simulator plugin `bullet`. Only constant-initialised tables live here:
// the loader reads the manifest before any plugin code runs.
#include <array>

#include "bullet_goto_targets.hpp"
#include "ho2/register.hpp"
#include "ho2/tasks/goto_targets.hpp"

namespace {

constexpr std::array<ho2::SettingSpec, 5> kBulletSettings = {{
    {"task", ho2::SettingType::String, "\"goto_targets\"", 0.0, 0.0,
     "task: go to the target that the task index selects (HO2 paper, A.1, B.4)", "goto_targets"},
    {"body", ho2::SettingType::String, "\"ball\"", 0.0, 0.0,
     "the body that moves: ball (proprio 16, action 2) or ant (proprio 41, action 8)", "ball|ant"},
    {"physics_dt", ho2::SettingType::Float, "0.01", 1.0e-4, 0.05, "seconds per Bullet step", nullptr},
    {"substeps", ho2::SettingType::Int, "5", 1.0, 100.0,
     "Bullet steps per control step (control step = physics_dt * substeps)", nullptr},
    {"max_episode_steps", ho2::SettingType::Int, "400", 1.0, 1.0e6, "time limit in control steps (truncates)",
     nullptr},
}};

// The MuJoCo plugin's room and target geometry, so both backends pose the same task.
constexpr auto kSettings =
    ho2::concat_setting_specs(kBulletSettings, ho2::goto_targets_setting_specs({"4.0", "0.5", "2.0", "0.5"}));

}  // namespace

HO2_REGISTER_SIMULATOR(bullet, ho2::BulletGotoTargets, "1.0.0",
                       "Bullet 3.24 goto_targets (Ball, Ant) with the MuJoCo plugin's layout", kSettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, bullet))
