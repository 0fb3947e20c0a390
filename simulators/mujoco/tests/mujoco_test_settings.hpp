#pragma once
// The mujoco plugin's settings as the loader resolves them: every default, then
// `assignments` ("key=value", as `--set` takes them).
#include <cstdint>
#include <string>
#include <vector>

#include "ho2/experiment_config.hpp"
#include "ho2/plugin_loader.hpp"
#include "task_table.hpp"

inline ho2::Settings mujoco_settings(const std::vector<std::string>& assignments) {
  const auto schema = ho2::make_schema(ho2::mujoco::plugin_settings().data(),
                                       static_cast<std::uint32_t>(ho2::mujoco::plugin_settings().size()));
  return ho2::resolve_settings(schema, "simulator", assignments);
}
