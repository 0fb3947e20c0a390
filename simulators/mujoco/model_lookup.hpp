#pragma once
// Name -> index look-ups that fail loudly: a model that lacks an element a task
// relies on is a programming error in the model file, found at construction.
#include <mujoco/mujoco.h>

namespace ho2::mujoco {

// Id of the element `name` of type `type` (mjOBJ_BODY, mjOBJ_SITE, ...); throws
// std::runtime_error naming the model when there is none.
int require_id(const mjModel& model, mjtObj type, const char* name);

// Index into mjData::mocap_pos of the mocap body `name`; throws when the body is
// missing or is not a mocap body.
int require_mocap(const mjModel& model, const char* name);

}  // namespace ho2::mujoco
