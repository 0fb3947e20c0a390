#include "ho2/analysis/option_rollouts.hpp"

#include "ho2/runtime/trainer.hpp"

namespace ho2 {

OptionRollouts record_option_rollouts(const CheckpointState& checkpoint, const std::filesystem::path& config_file,
                                      int episodes_per_task) {
  OptionRollouts r;
  evaluate_checkpoint(checkpoint, config_file, episodes_per_task, [&](const EvalStep& s) {
    r.observation_size = static_cast<int>(s.observation.size());
    r.action_size = static_cast<int>(s.action.size());
    r.observations.insert(r.observations.end(), s.observation.begin(), s.observation.end());
    r.actions.insert(r.actions.end(), s.action.begin(), s.action.end());
    r.options.push_back(s.option);
    r.tasks.push_back(s.task);
    r.episodes.push_back(s.task * episodes_per_task + s.episode);
  });
  return r;
}

}  // namespace ho2
