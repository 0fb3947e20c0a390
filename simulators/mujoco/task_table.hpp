#pragma once
// The tasks the mujoco plugin offers, looked up by the `task` setting.
#include <memory>
#include <span>

#include "ho2/abi.hpp"
#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"

namespace ho2::mujoco {

using TaskFactory = std::unique_ptr<Simulator>(const Settings&);

struct TaskEntry {
  const char* name;   // value of the `task` setting
  TaskFactory* make;  // builds the task from the plugin's resolved settings
};

std::span<const TaskEntry> task_table();

// The plugin's settings table (what its descriptor exports).
std::span<const SettingSpec> plugin_settings();

// The task the `task` setting names. Throws std::invalid_argument for an unknown name.
std::unique_ptr<Simulator> make_task(const Settings& settings);

}  // namespace ho2::mujoco
