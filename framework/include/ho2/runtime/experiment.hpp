#pragma once
// The builder: turns a validated ExperimentConfig into plugin objects. Every part
// of a run (actors, learner, evaluator) asks it for the instances it owns, so a
// plugin is only ever created through its factory with its resolved settings.
#include <cstdint>
#include <memory>

#include "ho2/env_spec.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/inference_engine.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/plugin_ptr.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/simulator.hpp"

namespace ho2 {

class Experiment {
 public:
  // Builds a probe simulator for the task layout and checks the settings that name
  // its observation groups and tasks (ConfigError at their place in the file).
  explicit Experiment(ExperimentConfig config);

  const ExperimentConfig& config() const { return config_; }
  // The task layout, read from a probe simulator instance.
  const EnvSpec& env() const { return env_; }
  std::uint64_t seed() const { return static_cast<std::uint64_t>(config_.experiment.get_int("seed")); }

  PluginPtr<Simulator> make_simulator() const;
  // Every policy of a run is built with the same network seed, so all copies share
  // one architecture and start from the same parameters.
  PluginPtr<PolicyHead> make_policy() const;
  PluginPtr<InferenceEngine> make_inference() const;
  PluginPtr<Optimizer> make_optimizer(const OptimizerContext& context) const;
  // The optimizer's context for a run's policy, target policy and inference engine.
  OptimizerContext optimizer_context(PolicyHead& policy, PolicyHead& target_policy, InferenceEngine& inference) const;
  // Builds one instance of every plugin and drops it: the errors only a built plugin
  // reports, found without training (`ho2 check`).
  void build_each_plugin() const;

 private:
  PluginPtr<Simulator> make_full_simulator() const;
  PluginPtr<Simulator> with_task_subset(PluginPtr<Simulator> sim) const;

  ExperimentConfig config_;
  EnvSpec env_;
};

}  // namespace ho2
