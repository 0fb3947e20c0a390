#pragma once
// Evaluation: M episodes of every task with the mean action (or sampled), on an
// instance of its own, with seeds that depend only on the experiment seed and the
// evaluation's index, so every evaluation of a run sees the same episodes.
#include <cstdint>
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

class Evaluator {
 public:
  Evaluator(const Experiment& experiment, int episodes_per_task, bool use_mean);
  // Takes a copy of the policy's parameters for the next run().
  void set_parameters(const ParameterSet& parameters) { policy_.copy_parameters(parameters); }
  // Runs the episodes; `env_steps` labels the result.
  EvalResult run(std::int64_t env_steps);

 private:
  const Experiment& experiment_;
  int episodes_;
  bool use_mean_;
  PluginPtr<Simulator> sim_;
  ActingPolicy policy_;
};

}  // namespace ho2
