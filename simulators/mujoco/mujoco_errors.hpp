#pragma once
// MuJoCo reports fatal errors through mju_error, whose default handler prints, appends
// to MUJOCO_LOG.TXT and exits the process. The plugin installs a handler (process
// wide, once) that throws MujocoError instead, so the runtime ends the run as a plugin
// fault naming the simulator, with its checkpoints intact. Warnings keep MuJoCo's
// handler: they are counted in mjData::warning, which the blow-up detection reads.
#include <stdexcept>

namespace ho2::mujoco {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void install_error_handler();

}  // namespace ho2::mujoco
