#pragma once
// The learner the benchmarks step: MPO, RHPO or HO2 at the HO2 paper's gym sizes
// (Table 3: batch 256, 20 action samples, 256-256 networks, 4 options; hopper:
// observation 11, action 3) on a batch of random segments. Shared by bench_learner
// and bench_distributed, which compile the policy, inference and optimizer sources in.
#include <memory>
#include <string>
#include <vector>

#include "ho2/experiment_config.hpp"
#include "ho2/rng.hpp"
#include "../../optimizers/mpo/mpo_optimizer.hpp"
#include "../../optimizers/mpo/mpo_settings.hpp"
#include "../../plugins/forward/forward_inference.hpp"
#include "../../policies/gaussian/gaussian_policy.hpp"
#include "../../policies/gaussian/gaussian_settings.hpp"
#include "../../policies/mixture/mixture_policy.hpp"
#include "../../policies/mixture/mixture_settings.hpp"
#include "../../policies/options/options_policy.hpp"
#include "../../policies/options/options_settings.hpp"

namespace {

constexpr int kBatch = 256;
constexpr int kObservation = 11;
constexpr int kAction = 3;
constexpr int kSamples = 20;

inline ho2::EnvSpec hopper_like() {
  ho2::EnvSpec env;
  env.groups = {{"proprio", 0, kObservation}};
  env.observation_size = kObservation;
  env.action_size = kAction;
  env.action_low.assign(kAction, -1.0f);
  env.action_high.assign(kAction, 1.0f);
  env.task_names = {"run"};
  env.max_episode_steps = 1000;
  return env;
}

template <std::size_t N>
ho2::Settings resolve(const ho2::SettingSpec (&table)[N], const char* section, const std::vector<std::string>& set) {
  return ho2::resolve_settings(ho2::make_schema(table, N), section, set);
}

// The HO2 paper's pixel experiments (B.2): `cameras` RGB images of size x size beside
// `proprio` floats, action `action` (ball_in_cup: 2 cameras 64x64, 28 floats, 4 actions;
// stacking: 3 cameras).
inline ho2::EnvSpec pixel_env(int proprio, int action, int cameras, int size) {
  ho2::EnvSpec env = hopper_like();
  env.groups = {{"proprio", 0, proprio}};
  env.observation_size = proprio;
  env.action_size = action;
  env.action_low.assign(static_cast<std::size_t>(action), -1.0f);
  env.action_high.assign(static_cast<std::size_t>(action), 1.0f);
  for (int c = 0; c < cameras; ++c) env.add_image("camera" + std::to_string(c), size, size);
  return env;
}

// `set`: policy settings beside the defaults (e.g. the conv channels).
inline std::unique_ptr<ho2::PolicyHead> make_policy(const std::string& algo, const ho2::EnvSpec& env, std::uint64_t seed,
                                                    std::vector<std::string> set = {}) {
  if (algo == "mpo")
    return std::make_unique<ho2::GaussianPolicy>(resolve(ho2::kGaussianPolicySettings, "policy", set), env, seed);
  set.push_back("num_options=4");
  if (algo == "rhpo")
    return std::make_unique<ho2::MixturePolicy>(resolve(ho2::kMixturePolicySettings, "policy", set), env, seed);
  return std::make_unique<ho2::OptionPolicy>(resolve(ho2::kOptionPolicySettings, "policy", set), env, seed);
}

// Random segments; image columns uniform in [0, 1] as the replay's pixels / 255.
inline ho2::SegmentBatch random_batch(const ho2::EnvSpec& env, int T, int K, std::uint64_t seed, int batch = kBatch) {
  ho2::Rng rng(seed);
  ho2::SegmentBatch b;
  b.steps = T;
  b.batch = batch;
  b.observations.resize((T + 1) * batch, env.input_size());
  for (Eigen::Index r = 0; r < b.observations.rows(); ++r)
    for (Eigen::Index c = 0; c < b.observations.cols(); ++c)
      b.observations(r, c) = static_cast<float>(c < env.observation_size ? rng.normal() : rng.uniform());
  b.actions.resize(T * batch, env.action_size);
  for (Eigen::Index i = 0; i < b.actions.size(); ++i) b.actions.data()[i] = static_cast<float>(2 * rng.uniform() - 1);
  b.rewards.resize(T * batch, 1);
  for (Eigen::Index i = 0; i < b.rewards.size(); ++i) b.rewards.data()[i] = static_cast<float>(rng.uniform());
  b.options.resize(static_cast<std::size_t>(T * batch));
  for (int& o : b.options) o = static_cast<int>(rng.next() % static_cast<std::uint64_t>(K));
  b.discounts.assign(static_cast<std::size_t>(T * batch), 1.0f);
  b.valid.assign(static_cast<std::size_t>(T * batch), 1.0f);
  b.tasks.assign(batch, 0);
  return b;
}

// A policy, its target, the inference and the optimizer of one algorithm, ready to step.
struct BenchLearner {
  ho2::EnvSpec env;
  std::unique_ptr<ho2::PolicyHead> policy, target;
  std::unique_ptr<ho2::ForwardInference> inference;
  std::unique_ptr<ho2::MpoOptimizer> optimizer;
  ho2::SegmentBatch batch;

  BenchLearner(const std::string& algo, int T) : BenchLearner(algo, T, hopper_like(), {}, {}, kBatch) {}
  // At `environment` with policy and optimizer settings beside the defaults.
  BenchLearner(const std::string& algo, int T, ho2::EnvSpec environment, const std::vector<std::string>& policy_set,
               const std::vector<std::string>& optimizer_set, int batch_size)
      : env(std::move(environment)), policy(make_policy(algo, env, 1, policy_set)),
        target(make_policy(algo, env, 2, policy_set)) {
    ho2::Settings inference_settings("inference");
    inference_settings.set("action_conditioning", true);
    inference = std::make_unique<ho2::ForwardInference>(inference_settings);
    const ho2::OptimizerContext context{&env, policy.get(), target.get(), inference.get(), 7};
    optimizer = std::make_unique<ho2::MpoOptimizer>(resolve(ho2::mpo::kMpoSettings, "optimizer", optimizer_set), context);
    batch = random_batch(env, T, policy->num_options(), 3, batch_size);
  }
};

}  // namespace
