#include "ho2/runtime/experiment.hpp"

namespace ho2 {

Experiment::Experiment(ExperimentConfig config) : config_(std::move(config)) {
  env_ = make_simulator()->spec();
}

PluginPtr<Simulator> Experiment::make_simulator() const {
  const auto& s = config_.simulator;
  return config_.registry->library(PluginKind::Simulator, s.plugin).create_simulator(s.plugin, s.settings);
}

PluginPtr<PolicyHead> Experiment::make_policy() const {
  const auto& s = config_.policy;
  return config_.registry->library(PluginKind::PolicyHead, s.plugin)
      .create_policy(s.plugin, s.settings, env_, Rng(seed()).split(0x706f6c).next());
}

PluginPtr<InferenceEngine> Experiment::make_inference() const {
  const auto& s = config_.inference;
  return config_.registry->library(PluginKind::InferenceEngine, s.plugin).create_inference(s.plugin, s.settings);
}

PluginPtr<Optimizer> Experiment::make_optimizer(const OptimizerContext& context) const {
  const auto& s = config_.optimizer;
  return config_.registry->library(PluginKind::Optimizer, s.plugin).create_optimizer(s.plugin, s.settings, context);
}

}  // namespace ho2
