#pragma once
// The stacking task (HO2 paper, appendix B.2, Tables 5-6): a parallel gripper on a gantry over a
// basket with three cubes; seven rewards (REACH ... STACK_AND_LEAVE, Eq. 10-12)
// reported every step. See the plugin README for the action and observation layout.
#include <memory>

#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"

namespace ho2::mujoco {

std::unique_ptr<Simulator> make_stacking(const Settings& settings);

}  // namespace ho2::mujoco
