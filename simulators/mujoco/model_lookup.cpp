#include "model_lookup.hpp"

#include <stdexcept>
#include <string>

namespace ho2::mujoco {

int require_id(const mjModel& model, mjtObj type, const char* name) {
  const int id = mj_name2id(&model, type, name);
  if (id < 0)
    throw std::runtime_error(std::string("mujoco: model '") + model.names + "' has no " +
                             mju_type2Str(type) + " named '" + name + "'");
  return id;
}

int require_mocap(const mjModel& model, const char* name) {
  const int mocap = model.body_mocapid[require_id(model, mjOBJ_BODY, name)];
  if (mocap < 0) throw std::runtime_error(std::string("mujoco: body '") + name + "' is not a mocap body");
  return mocap;
}

}  // namespace ho2::mujoco
