#pragma once
// Evaluation: M episodes of every task with the mean action (or sampled), on an
// instance of its own, with seeds that depend only on the experiment seed and the
// evaluation's index, so every evaluation of a run sees the same episodes.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "ho2/plugin_ptr.hpp"
#include "ho2/runtime/acting_policy.hpp"
#include "ho2/simulator.hpp"

namespace ho2 {

class Experiment;

struct EvalResult {
  std::int64_t env_steps = 0;        // training steps when it ran
  std::vector<double> return_mean;   // per task: mean return of that task's reward
  std::vector<double> success_rate;  // per task: fraction of episodes that succeeded
  double mean_return() const;
  double mean_success() const;
};

// One evaluation step as the policy chose it, before the simulator stepped: the
// option analysis (`ho2 analyze`) records these, evaluation itself ignores them.
struct EvalStep {
  int task = 0;
  int episode = 0;  // index among this task's episodes
  int step = 0;     // step within the episode (0 starts it)
  int option = 0;
  std::span<const float> observation;  // s_t
  std::span<const float> action;       // a_t
  double episode_return = 0;           // the task's reward summed over the steps before t
  // The evaluation's simulator, in state s_t: an observer may render it (`ho2 video`)
  // but must not step or reset it.
  Simulator* simulator = nullptr;
};
using EvalObserver = std::function<void(const EvalStep&)>;

class Evaluator {
 public:
  Evaluator(const Experiment& experiment, int episodes_per_task, bool use_mean);
  // Takes a copy of the policy's parameters and their observation scaling for the
  // next run().
  void set_parameters(const ParameterSet& parameters, const ObservationScaling& scaling) {
    policy_.copy_parameters(parameters, scaling);
  }
  // Runs the episodes; `env_steps` labels the result. `observer`, when set, sees
  // every step.
  EvalResult run(std::int64_t env_steps, const EvalObserver& observer = {});

 private:
  const Experiment& experiment_;
  int episodes_;
  bool use_mean_;
  PluginPtr<Simulator> sim_;
  ActingPolicy policy_;
};

}  // namespace ho2
