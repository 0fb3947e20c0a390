#include "ho2/runtime/experiment.hpp"

#include <algorithm>
#include <vector>

#include "ho2/errors.hpp"

namespace ho2 {
namespace {

// [runner] tasks: the simulator seen through a subset of its tasks. Task i of the
// subset is the simulator's task map_[i]; rewards are those of the subset, in its
// order. Observations (including a task one-hot group) are the simulator's own.
class TaskSubset final : public Simulator {
 public:
  TaskSubset(PluginPtr<Simulator> inner, const std::vector<std::string>& names, const std::filesystem::path& file)
      : inner_(std::move(inner)), spec_(inner_->spec()) {
    const std::vector<std::string>& all = inner_->spec().task_names;
    std::vector<ConfigDiagnostic> problems;
    for (const std::string& name : names) {
      const auto it = std::find(all.begin(), all.end(), name);
      std::string known;
      for (const auto& t : all) known += (known.empty() ? "" : ", ") + t;
      if (it == all.end())
        problems.push_back({file.string(), 0, 0, "runner.tasks", "'" + name + "' is not a task of the simulator (tasks: " + known + ")"});
      else if (std::find(map_.begin(), map_.end(), static_cast<int>(it - all.begin())) != map_.end())
        problems.push_back({file.string(), 0, 0, "runner.tasks", "'" + name + "' is listed twice"});
      else
        map_.push_back(static_cast<int>(it - all.begin()));
    }
    if (!problems.empty()) throw ConfigError(problems);
    spec_.task_names = names;
    full_rewards_.resize(all.size());
  }
  const EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed, int task, std::span<float> observation) override {
    inner_->reset(seed, map_.at(static_cast<std::size_t>(task)), observation);
  }
  StepResult step(std::span<const float> action, std::span<float> observation, std::span<float> rewards) override {
    const StepResult r = inner_->step(action, observation, full_rewards_);
    for (std::size_t i = 0; i < map_.size(); ++i) rewards[i] = full_rewards_[static_cast<std::size_t>(map_[i])];
    return r;
  }

 private:
  PluginPtr<Simulator> inner_;
  EnvSpec spec_;
  std::vector<int> map_;
  std::vector<float> full_rewards_;
};

}  // namespace

Experiment::Experiment(ExperimentConfig config) : config_(std::move(config)) {
  env_ = make_simulator()->spec();
}

PluginPtr<Simulator> Experiment::make_simulator() const {
  const auto& s = config_.simulator;
  auto sim = config_.registry->library(PluginKind::Simulator, s.plugin).create_simulator(s.plugin, s.settings);
  const std::vector<std::string>& tasks = config_.runner.get_string_list("tasks");
  if (tasks.empty()) return sim;
  return make_local<Simulator>(new TaskSubset(std::move(sim), tasks, config_.file));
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
