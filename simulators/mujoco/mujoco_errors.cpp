#include "mujoco_errors.hpp"

#include <mujoco/mujoco.h>

#include <mutex>
#include <string>

namespace ho2::mujoco {
namespace {

// Called by mju_error; never returns. MuJoCo's C code is built with unwind tables
// (amd64 default), so the exception passes through its frames to the caller.
void throw_mujoco_error(const char* message) { throw MujocoError(std::string("MuJoCo error: ") + message); }

}  // namespace

void install_error_handler() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_error = &throw_mujoco_error; });
}

}  // namespace ho2::mujoco
