#include "ho2/runtime/experiment.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "ho2/rng.hpp"

namespace ho2 {
namespace {

// [runner] tasks: the simulator seen through a subset of its tasks, named in
// runner.tasks (which check_simulator_references has checked). Task i of the subset
// is the simulator's task map_[i]; rewards are those of the subset, in its order.
// Observations (including a task one-hot group), images and cameras are the
// simulator's own.
class TaskSubset final : public Simulator {
 public:
  TaskSubset(PluginPtr<Simulator> inner, const std::vector<std::string>& names)
      : inner_(std::move(inner)), spec_(inner_->spec()) {
    const std::vector<std::string>& all = inner_->spec().task_names;
    for (const std::string& name : names) {
      const auto it = std::find(all.begin(), all.end(), name);
      if (it == all.end()) throw std::invalid_argument("runner.tasks: '" + name + "' is not a task of the simulator");
      map_.push_back(static_cast<int>(it - all.begin()));
    }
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
  void observe_images(std::span<std::uint8_t> pixels) override { inner_->observe_images(pixels); }
  std::vector<std::string> cameras() const override { return inner_->cameras(); }
  void render(const std::string& camera, int width, int height, std::span<std::uint8_t> rgb) override {
    inner_->render(camera, width, height, rgb);
  }

 private:
  PluginPtr<Simulator> inner_;
  EnvSpec spec_;
  std::vector<int> map_;
  std::vector<float> full_rewards_;
};

}  // namespace

Experiment::Experiment(ExperimentConfig config) : config_(std::move(config)) {
  PluginPtr<Simulator> probe = make_full_simulator();
  check_simulator_references(config_, probe->spec());
  env_ = with_task_subset(std::move(probe))->spec();
}

PluginPtr<Simulator> Experiment::make_full_simulator() const {
  const auto& s = config_.simulator;
  return config_.registry->library(PluginKind::Simulator, s.plugin).create_simulator(s.plugin, s.settings);
}

PluginPtr<Simulator> Experiment::with_task_subset(PluginPtr<Simulator> sim) const {
  const std::vector<std::string>& tasks = config_.runner.get_string_list("tasks");
  if (tasks.empty()) return sim;
  return make_local<Simulator>(new TaskSubset(std::move(sim), tasks));
}

PluginPtr<Simulator> Experiment::make_simulator() const { return with_task_subset(make_full_simulator()); }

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

OptimizerContext Experiment::optimizer_context(PolicyHead& policy, PolicyHead& target_policy,
                                               InferenceEngine& inference) const {
  OptimizerContext ctx;
  ctx.env = &env_;
  ctx.policy = &policy;
  ctx.target_policy = &target_policy;
  ctx.inference = &inference;
  ctx.seed = Rng(seed()).split(0x0971).next();
  return ctx;
}

void Experiment::build_each_plugin() const {
  const PluginPtr<PolicyHead> policy = make_policy();
  const PluginPtr<PolicyHead> target_policy = make_policy();
  const PluginPtr<InferenceEngine> inference = make_inference();
  make_optimizer(optimizer_context(*policy, *target_policy, *inference));
}

}  // namespace ho2
