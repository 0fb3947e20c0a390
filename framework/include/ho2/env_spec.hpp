#pragma once
// What a simulator task looks like from the outside: observation groups, action
// bounds and the tasks whose rewards every step reports.
#include <string>
#include <vector>

namespace ho2 {

// A named block of the flat observation vector, columns [offset, offset + size).
struct ObservationGroup {
  std::string name;  // e.g. "proprio", "targets", "task"
  int offset = 0;
  int size = 0;
};

struct EnvSpec {
  std::vector<ObservationGroup> groups;  // contiguous, in order, covering the observation
  int observation_size = 0;
  int action_size = 0;
  std::vector<float> action_low;   // action_size entries
  std::vector<float> action_high;  // action_size entries
  std::vector<std::string> task_names;  // one reward per task is reported each step
  int max_episode_steps = 0;            // time limit: reaching it truncates
  double control_dt = 0.0;              // seconds of simulated time per step

  int num_tasks() const { return static_cast<int>(task_names.size()); }
  // Returns nullptr when no group has that name.
  const ObservationGroup* group(const std::string& name) const {
    for (const auto& g : groups)
      if (g.name == name) return &g;
    return nullptr;
  }
};

}  // namespace ho2
