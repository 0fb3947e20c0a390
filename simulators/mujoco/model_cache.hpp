#pragma once
// Compiled MuJoCo models, shared by every instance of a task: an mjModel is
// read-only during simulation, so one copy per model file serves all instances
// (each instance owns only its mjData).
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "ho2/settings.hpp"

namespace ho2::mujoco {

// Full path of `file` inside the models directory: the `model_dir` setting when it
// is not empty, else the source tree's simulators/mujoco/models, else the installed
// share/ho2/mujoco/models. Throws std::runtime_error when no candidate holds `file`.
std::string resolve_model_path(const Settings& settings, const std::string& file);

// The compiled model of `path`, loaded on first use and kept while any instance
// holds it. Thread-safe. Throws std::runtime_error with MuJoCo's message when the
// file does not compile.
std::shared_ptr<const mjModel> shared_model(const std::string& path);

}  // namespace ho2::mujoco
