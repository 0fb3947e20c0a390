// The mujoco plugin's entry point: its task table, its settings and its
// registration. To add a task: include its header, add one row to kTasks, append
// its name to kTaskChoices (a static_assert keeps the two in step) and concatenate its
// own settings table into kSettings.
#include "task_table.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

#include "ho2/register.hpp"
#include "ho2/tasks/goto_targets.hpp"
#include "mujoco_simulator.hpp"
#include "tasks/ball_in_cup.hpp"
#include "tasks/goto_targets.hpp"
#include "tasks/gym_locomotion.hpp"
#include "tasks/stacking.hpp"

namespace ho2::mujoco {
namespace {

constexpr TaskEntry kTasks[] = {
    {"goto_targets", &make_goto_targets},
    {"hopper", &make_gym_hopper},
    {"walker2d", &make_gym_walker2d},
    {"halfcheetah", &make_gym_halfcheetah},
    {"ant", &make_gym_ant},
    {"ball_in_cup", &make_ball_in_cup},
    {"stacking", &make_stacking},
};

// Every task of kTasks, in order, '|'-separated: the `task` setting's choices.
constexpr const char kTaskChoices[] = "goto_targets|hopper|walker2d|halfcheetah|ant|ball_in_cup|stacking";

constexpr bool choices_name_every_task() {
  std::string_view rest = kTaskChoices;
  for (std::size_t i = 0; i < std::size(kTasks); ++i) {
    const std::string_view name = kTasks[i].name;
    if (!rest.starts_with(name)) return false;
    rest.remove_prefix(name.size());
    if (i + 1 < std::size(kTasks)) {
      if (!rest.starts_with('|')) return false;
      rest.remove_prefix(1);
    }
  }
  return rest.empty();
}
static_assert(choices_name_every_task(), "kTaskChoices must list the names of kTasks, in order, '|'-separated");

}  // namespace

constexpr std::array<SettingSpec, 7> kCommonSettings = {{
    {"task", SettingType::String, "\"goto_targets\"", 0, 0, "which task to simulate", kTaskChoices},
    {"model_dir", SettingType::String, "\"\"", 0, 0,
     "folder of the MJCF model files; empty: the source tree's, else the installed one", nullptr},
    {"image_cameras", SettingType::StringList, "[]", 0, 0,
     "cameras whose RGB images join the observation, one image group each, named after the camera (\"free\": "
     "MuJoCo's default view)",
     nullptr},
    {"image_width", SettingType::Int, "64", 4, 1024, "width of every observation image (HO2 paper, B.2: 64)", nullptr},
    {"image_height", SettingType::Int, "64", 4, 1024, "height of every observation image (HO2 paper, B.2: 64)", nullptr},
    {"image_multisamples", SettingType::Int, "0", 0, 16,
     "MSAA samples of observation images (0: none; each sample multiplies the software rasteriser's cost)", nullptr},
    {"image_shadow_size", SettingType::Int, "256", 1, 8192,
     "shadow map size of observation images (MuJoCo's default 4096 costs more than the scene at 64x64)", nullptr},
}};

// Common settings first, then each task's own table (concat_setting_specs nests).
constexpr auto kSettings =
    concat_setting_specs(concat_setting_specs(kCommonSettings, kGotoTargetsSettings), kGymSettings);

std::span<const TaskEntry> task_table() { return kTasks; }

std::span<const SettingSpec> plugin_settings() { return kSettings; }

std::unique_ptr<Simulator> make_task(const Settings& settings) {
  const std::string& name = settings.get_string("task");
  for (const TaskEntry& entry : kTasks)
    if (name == entry.name) return entry.make(settings);
  throw std::invalid_argument("mujoco: unknown task '" + name + "' (choices: " + kTaskChoices + ")");
}

}  // namespace ho2::mujoco

HO2_REGISTER_SIMULATOR(mujoco, ho2::mujoco::MujocoSimulator, "1.0.0",
                       "MuJoCo 2.2.2 tasks (the task setting lists them)", ho2::mujoco::kSettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, mujoco))
