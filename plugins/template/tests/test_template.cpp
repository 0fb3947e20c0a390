// The template plugins, linked in directly: each passes its kind's conformance suite
// with the default settings, and does what its header promises.
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "../template_inference.hpp"
#include "../template_optimizer.hpp"
#include "../template_policy.hpp"
#include "../template_simulator.hpp"
#include "ho2/ad/ops.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/conformance.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/plugin_loader.hpp"

namespace ho2 {

namespace {

template <std::size_t N>
Settings defaults(const std::array<SettingSpec, N>& table, const char* section,
                  const std::vector<std::string>& assignments = {}) {
  return resolve_settings(make_schema(table.data(), static_cast<std::uint32_t>(N)), section, assignments);
}

std::string failures(const ConformanceReport& report) {
  std::string out;
  for (const auto& c : report.checks)
    if (!c.passed) out += c.name + ": " + c.detail + "\n";
  return out;
}

// A one-task, one-step batch of B segments for the optimizer.
SegmentBatch bc_batch(const EnvSpec& env, int batch, float action) {
  SegmentBatch b;
  b.steps = 1;
  b.batch = batch;
  b.observations = Matrix::Ones(2 * batch, env.observation_size);
  b.actions = Matrix::Constant(batch, env.action_size, action);
  b.rewards = Matrix::Zero(batch, env.num_tasks());
  b.options.assign(static_cast<std::size_t>(batch), 0);
  b.discounts.assign(static_cast<std::size_t>(batch), 1.f);
  b.valid.assign(static_cast<std::size_t>(batch), 1.f);
  b.tasks.assign(static_cast<std::size_t>(batch), 0);
  return b;
}

}  // namespace

TEST_CASE("template plugins pass their conformance suites") {
  const Settings sim = defaults(kTemplateSimulatorSettings, "simulator");
  const ConformanceReport s = check_simulator([&] { return make_local<Simulator>(new TemplateSimulator(sim)); });
  CHECK_MESSAGE(s.passed(), failures(s));

  const Settings pol = defaults(kTemplatePolicySettings, "policy");
  const EnvSpec env = policy_conformance_env();
  const ConformanceReport p = check_policy_head(
      [&](std::uint64_t seed) { return make_local<PolicyHead>(new TemplatePolicy(pol, env, seed)); }, env);
  CHECK_MESSAGE(p.passed(), failures(p));

  const Settings inf = defaults(kTemplateInferenceSettings, "inference");
  const ConformanceReport i = check_inference_engine([&] { return make_local<InferenceEngine>(new TemplateInference(inf)); });
  CHECK_MESSAGE(i.passed(), failures(i));

  const Settings opt = defaults(kTemplateOptimizerSettings, "optimizer");
  for (const bool flat : {false, true}) {
    OptimizerConformanceOptions options;
    if (flat) {
      options.num_options = 1;
      options.controller = false;
      options.terminations = false;
    }
    const ConformanceReport o = check_optimizer(
        [&](const OptimizerContext& c) { return make_local<Optimizer>(new TemplateOptimizer(opt, c)); }, options);
    CHECK_MESSAGE(o.passed(), failures(o));
  }
}

TEST_CASE("template simulator: a braking controller reaches the origin and terminates with success") {
  TemplateSimulator sim(defaults(kTemplateSimulatorSettings, "simulator"));
  std::array<float, 2> obs{};
  std::array<float, 1> reward{}, action{};
  sim.reset(7, 0, obs);
  CHECK(std::abs(obs[0]) >= 0.1f);
  CHECK(obs[1] == 0.f);
  StepResult r;
  int steps = 0;
  for (; steps < sim.spec().max_episode_steps; ++steps) {
    action[0] = -2.f * obs[0] - 1.f * obs[1];  // PD control, clipped by the simulator
    r = sim.step(action, obs, reward);
    CHECK(reward[0] <= 0.f);
    if (r.terminated || r.truncated) break;
  }
  CHECK(r.terminated);
  CHECK(r.success);
  CHECK_FALSE(r.truncated);
  CHECK(reward[0] > -0.05f);
}

TEST_CASE("template simulator: doing nothing is truncated at the time limit; walls stop the point") {
  TemplateSimulator sim(defaults(kTemplateSimulatorSettings, "simulator", {"max_episode_steps=30"}));
  std::array<float, 2> obs{};
  std::array<float, 1> reward{}, push{};
  sim.reset(3, 0, obs);
  push[0] = obs[0] > 0 ? 100.f : -100.f;  // away from the origin, far out of bounds
  StepResult r;
  for (int t = 0; t < 30; ++t) r = sim.step(push, obs, reward);
  CHECK(r.truncated);
  CHECK_FALSE(r.terminated);
  CHECK(std::abs(obs[0]) == doctest::Approx(1.0));
  CHECK(reward[0] == doctest::Approx(-1.0));
  const std::array<float, 2> two_actions{};
  CHECK_THROWS_AS(sim.step(two_actions, obs, reward), std::invalid_argument);
}

TEST_CASE("template policy: K = 1, the initial stddev, one mean head per task") {
  const EnvSpec env = policy_conformance_env();
  TemplatePolicy policy(defaults(kTemplatePolicySettings, "policy", {"init_stddev=0.25"}), env, 1);
  CHECK(policy.num_options() == 1);
  Tape tape;
  const Matrix obs = Matrix::Ones(2, env.observation_size);
  const std::array<int, 2> tasks = {0, 1};
  const PolicyOutput out = policy.forward(tape, obs, tasks);
  CHECK_FALSE(out.controller_logits.has_value());
  CHECK_FALSE(out.termination_logits.has_value());
  CHECK((tape.value(out.stddev).array() - 0.25f).abs().maxCoeff() < 1e-6f);
  CHECK(tape.value(out.mean).row(0) != tape.value(out.mean).row(1));
}

TEST_CASE("template inference: the posterior is the controller's distribution") {
  TemplateInference engine(defaults(kTemplateInferenceSettings, "inference"));
  Tape tape;
  Matrix logits(2, 3);
  logits << 0.f, 1.f, 2.f, -1.f, 0.f, 3.f;
  PolicyOutput out;
  out.num_options = 3;
  out.action_size = 1;
  out.mean = tape.constant(Matrix::Zero(2, 3));
  out.stddev = tape.constant(Matrix::Ones(2, 3));
  out.controller_logits = tape.constant(logits);
  const SegmentInput in{1, 2, &out, nullptr, {}, nullptr};
  const Matrix post = tape.value(engine.log_posterior(tape, in)).array().exp().matrix();
  for (int r = 0; r < 2; ++r) {
    const Eigen::RowVectorXf want = logits.row(r).array().exp() / logits.row(r).array().exp().sum();
    CHECK((post.row(r) - want).cwiseAbs().maxCoeff() < 1e-6f);
  }
}

TEST_CASE("template optimizer: behaviour cloning moves the mean to the replayed action; save/load resumes") {
  const EnvSpec env = policy_conformance_env();
  const Settings ps = defaults(kTemplatePolicySettings, "policy");
  TemplatePolicy policy(ps, env, 1), target(ps, env, 2);
  OptimizerContext context{&env, &policy, &target, nullptr, 1};
  // At a learning rate of 0.01 the mean (0.47 from the action at the start) is within
  // 0.013 of it from step 75 to 300; at 0.05 Adam's steps kept it jittering by up to 0.07.
  TemplateOptimizer opt(defaults(kTemplateOptimizerSettings, "optimizer", {"learning_rate=0.01"}), context);
  const SegmentBatch batch = bc_batch(env, 4, 0.5f);
  // Its own metrics, in declared order: the loss first, then the weights' ESS (all 4
  // steps weigh the same: ESS 4) and the gradient norm.
  const std::vector<MetricInfo> declared = opt.metric_info();
  REQUIRE(declared.size() == 3);
  CHECK(declared[0].name == "weighted_nll");
  CHECK(declared[1].name == "weight_ess");
  CHECK(declared[2].name == "grad_norm");
  const Metrics first = opt.step(batch);
  REQUIRE(first.size() == 3);
  CHECK(first[1].second == doctest::Approx(4.0));
  CHECK(first[2].second > 0.0);
  const double first_loss = first[0].second;
  double loss = first_loss;
  for (int i = 0; i < 200; ++i) loss = opt.step(batch)[0].second;
  CHECK(loss < first_loss);
  Tape tape;
  const std::array<int, 1> task = {0};
  const PolicyOutput out = policy.forward(tape, Matrix::Ones(1, env.observation_size), task);
  CHECK((tape.value(out.mean).array() - 0.5f).abs().maxCoeff() < 0.05f);
  // The target follows the online policy.
  const PolicyOutput t = target.forward(tape, Matrix::Ones(1, env.observation_size), task);
  CHECK(tape.value(t.mean) == tape.value(out.mean));

  std::stringstream state;
  opt.save(state);
  TemplateOptimizer resumed(defaults(kTemplateOptimizerSettings, "optimizer", {"learning_rate=0.01"}), context);
  resumed.load(state);
  std::stringstream empty;
  CHECK_THROWS_AS(resumed.load(empty), SerializationError);

  // One step far better than the others takes nearly all the weight: ESS near 1.
  SegmentBatch skewed = bc_batch(env, 4, 0.5f);
  skewed.rewards(3, 0) = 10.f;
  const Metrics m = resumed.step(skewed);
  CHECK(m[1].first == "weight_ess");
  CHECK(m[1].second > 1.0);
  CHECK(m[1].second < 1.01);
}

}  // namespace ho2
