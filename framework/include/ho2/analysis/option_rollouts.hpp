#pragma once
// What the option analysis looks at: evaluation episodes of a trained agent with
// every step's option, action, observation and task recorded (HO2 paper, appendix A.1: "we
// evaluate the trained agent over 100 episodes").
#include <filesystem>
#include <vector>

#include "ho2/runtime/checkpoint.hpp"

namespace ho2 {

struct OptionRollouts {
  int observation_size = 0;
  int action_size = 0;
  std::vector<float> observations;  // steps x observation_size: s_t, where o_t and a_t were chosen
  std::vector<float> actions;       // steps x action_size
  std::vector<int> options;         // o_t
  std::vector<int> tasks;
  std::vector<int> episodes;  // episode of each step, unique over the recording
  std::size_t steps() const { return options.size(); }
};

// Runs `episodes_per_task` evaluation episodes of every task with the checkpoint's
// policy in the experiment it embeds, exactly as `ho2 eval` does (same seeds, same
// `eval_action`), and records every step. `config_file` names the experiment in
// diagnostics and anchors its relative plugin paths.
OptionRollouts record_option_rollouts(const CheckpointState& checkpoint, const std::filesystem::path& config_file,
                                      int episodes_per_task);

}  // namespace ho2
