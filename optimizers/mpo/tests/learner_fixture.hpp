#pragma once
// A tiny learner for the optimizer tests: linear Gaussian option heads (optional
// controller and terminations), the exact forward posterior of the framework's
// option filter, a two-task EnvSpec and random segments.
#include <optional>
#include <string>
#include <vector>

#include "ho2/ad/modules.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/options/option_filter.hpp"
#include "ho2/options/option_sampling.hpp"
#include "ho2/options/segment_filter.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/plugin_loader.hpp"
#include "../mpo_optimizer.hpp"
#include "../mpo_settings.hpp"

namespace mpo_test {

inline ho2::EnvSpec two_task_env() {
  ho2::EnvSpec env;
  env.groups = {{"proprio", 0, 3}, {"task", 3, 2}};
  env.observation_size = 5;
  env.action_size = 2;
  env.action_low = {-1.0f, -1.0f};
  env.action_high = {1.0f, 1.0f};
  env.task_names = {"a", "b"};
  env.max_episode_steps = 50;
  return env;
}

struct PolicyKind {
  int options = 3;
  bool controller = true;
  bool terminations = true;
};

class LinearOptionPolicy final : public ho2::PolicyHead {
 public:
  LinearOptionPolicy(const ho2::EnvSpec& env, PolicyKind kind, std::uint64_t seed)
      : rng_(seed),
        k_(kind.options),
        a_(env.action_size),
        mean_(params_, "mean", env.observation_size, k_ * a_, rng_),
        stddev_(params_, "stddev", env.observation_size, k_ * a_, rng_) {
    if (kind.controller) controller_.emplace(params_, "controller", env.observation_size, k_, rng_);
    if (kind.terminations) termination_.emplace(params_, "termination", env.observation_size, k_, rng_);
  }
  ho2::PolicyOutput forward(ho2::Tape& tape, const ho2::Matrix& observation, std::span<const int>) override {
    const ho2::Var x = tape.constant(observation);
    ho2::PolicyOutput out;
    out.num_options = k_;
    out.action_size = a_;
    out.mean = mean_(x);
    out.stddev = ho2::softplus(stddev_(x)) + 0.1f;
    if (controller_) out.controller_logits = (*controller_)(x);
    if (termination_) out.termination_logits = (*termination_)(x);
    return out;
  }
  ho2::ParameterSet& parameters() override { return params_; }
  int num_options() const override { return k_; }

 private:
  ho2::ParameterSet params_;
  ho2::Rng rng_;
  int k_, a_;
  ho2::Linear mean_, stddev_;
  std::optional<ho2::Linear> controller_, termination_;
};

class ForwardInference final : public ho2::InferenceEngine {
 public:
  ho2::Var log_posterior(ho2::Tape& tape, const ho2::SegmentInput& input) override {
    return ho2::option_filter(tape, ho2::segment_filter_input(tape, input, true, -1));
  }
  int act(ho2::OptionState& s, std::span<const float> c, std::span<const float> t, ho2::Rng& rng) override {
    return ho2::draw_option(s, c, t, rng);
  }
};

inline ho2::Settings mpo_settings(const std::vector<std::string>& assignments) {
  return ho2::resolve_settings(ho2::make_schema(ho2::mpo::kMpoSettings, std::size(ho2::mpo::kMpoSettings)), "optimizer",
                               assignments);
}

inline ho2::SegmentBatch random_batch(const ho2::EnvSpec& env, int T, int B, int K, std::uint64_t seed) {
  ho2::Rng rng(seed);
  ho2::SegmentBatch b;
  b.steps = T;
  b.batch = B;
  b.observations.resize((T + 1) * B, env.observation_size);
  for (Eigen::Index i = 0; i < b.observations.size(); ++i) b.observations.data()[i] = static_cast<float>(rng.normal());
  b.actions.resize(T * B, env.action_size);
  for (Eigen::Index i = 0; i < b.actions.size(); ++i) b.actions.data()[i] = static_cast<float>(rng.uniform() * 2 - 1);
  b.rewards.resize(T * B, env.num_tasks());
  for (Eigen::Index i = 0; i < b.rewards.size(); ++i) b.rewards.data()[i] = static_cast<float>(rng.uniform());
  b.options.resize(static_cast<std::size_t>(T * B));
  for (int& o : b.options) o = static_cast<int>(rng.next() % static_cast<std::uint64_t>(K));
  b.discounts.assign(static_cast<std::size_t>(T * B), 1.0f);
  b.valid.assign(static_cast<std::size_t>(T * B), 1.0f);
  b.tasks.assign(static_cast<std::size_t>(B), 0);
  b.behaviour_log_probs.assign(static_cast<std::size_t>(T * B), -1.0f);
  return b;
}

// Online and target policy, inference and an MpoOptimizer over them.
struct MpoLearner {
  ho2::EnvSpec env;
  LinearOptionPolicy policy, target;
  ForwardInference inference;
  std::unique_ptr<ho2::MpoOptimizer> optimizer;

  MpoLearner(const ho2::EnvSpec& e, PolicyKind kind, const std::vector<std::string>& settings, std::uint64_t seed = 1)
      : env(e), policy(env, kind, seed), target(env, kind, seed + 1) {
    ho2::OptimizerContext c{&env, &policy, &target, &inference, seed};
    optimizer = std::make_unique<ho2::MpoOptimizer>(mpo_settings(settings), c);
  }
};

inline double metric(const ho2::Metrics& m, const std::string& name) {
  for (const auto& [k, v] : m)
    if (k == name) return v;
  throw std::out_of_range("no metric " + name);
}

}  // namespace mpo_test
