// Registers the point mass as simulator plugin `pointmass`. Only constant-initialised
// tables live here: the loader reads the manifest before any plugin code runs.
#include <array>

#include "ho2/register.hpp"
#include "ho2/tasks/goto_targets.hpp"
#include "pointmass.hpp"

namespace {

constexpr std::array<ho2::SettingSpec, 5> kPointMassSettings = {{
    {"task", ho2::SettingType::String, "\"goto_targets\"", 0.0, 0.0,
     "task: go to the target that the task index selects (HO2 paper, A.1, B.4)", "goto_targets"},
    {"max_episode_steps", ho2::SettingType::Int, "100", 1.0, 1.0e6, "time limit in control steps (truncates)",
     nullptr},
    {"control_dt", ho2::SettingType::Float, "0.1", 1.0e-3, 1.0, "seconds of simulated time per step", nullptr},
    {"max_accel", ho2::SettingType::Float, "5.0", 1.0e-3, 1.0e3,
     "acceleration (m/s^2) commanded by a unit action component", nullptr},
    {"damping", ho2::SettingType::Float, "5.0", 1.0e-3, 1.0e3,
     "velocity damping rate (1/s); terminal speed per axis = max_accel / damping", nullptr},
}};

constexpr auto kSettings = ho2::concat_setting_specs(
    kPointMassSettings, ho2::goto_targets_setting_specs({"1.0", "0.2", "0.5", "0.1"}));

}  // namespace

HO2_REGISTER_SIMULATOR(pointmass, ho2::PointMass, "1.0.0",
                       "A damped point mass on a plane that goes to one of 3 targets", kSettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, pointmass))
