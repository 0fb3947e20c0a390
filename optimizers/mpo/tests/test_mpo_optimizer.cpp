// MpoOptimizer end to end on a tiny linear option policy: conformance (metrics,
// policy change, determinism, save/load) for flat, mixture and option policies and
// for every critic target; KLs of identical policies; the trust regions holding
// under tiny epsilons; the temperature found by the optimizer's dual steps.
#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "ho2/ad/adam.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/conformance.hpp"
#include "ho2/threads.hpp"
#include "../dual_variables.hpp"
#include "../option_critic.hpp"
#include "../temperature.hpp"
#include "learner_fixture.hpp"

namespace {

ho2::ConformanceReport conformance(mpo_test::PolicyKind kind, const std::vector<std::string>& settings) {
  ho2::OptimizerConformanceOptions o;
  o.num_options = kind.options;
  o.controller = kind.controller;
  o.terminations = kind.terminations;
  o.subject = "mpo";
  return ho2::check_optimizer(
      [&](const ho2::OptimizerContext& c) {
        return ho2::make_local<ho2::Optimizer>(new ho2::MpoOptimizer(mpo_test::mpo_settings(settings), c));
      },
      o);
}

std::string summary(const ho2::ConformanceReport& r) {
  std::string s;
  for (const auto& c : r.checks) s += c.name + ": " + (c.passed ? "pass" : "FAIL") + " (" + c.detail + ")\n";
  return s;
}

const std::vector<std::string> kSmall = {"critic_torso=[32, 32]", "action_samples=5"};

}  // namespace

TEST_CASE("mpo passes the optimizer conformance suite for flat, mixture and option policies") {
  for (mpo_test::PolicyKind kind : {mpo_test::PolicyKind{1, false, false}, mpo_test::PolicyKind{3, true, false},
                                    mpo_test::PolicyKind{3, true, true}}) {
    const auto report = conformance(kind, kSmall);
    INFO("K=" << kind.options << " terminations=" << kind.terminations << "\n" << summary(report));
    CHECK(report.passed());
  }
}

TEST_CASE("mpo passes the conformance suite with n-step, Retrace, per-task heads and the action penalty") {
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"critic_target=\"nstep\"", "n_step=2"},
        std::vector<std::string>{"critic_target=\"retrace\"", "retrace_lambda=0.9"},
        std::vector<std::string>{"critic_head=[8]", "action_penalty=true", "max_grad_norm=0.0"}}) {
    std::vector<std::string> settings = kSmall;
    settings.insert(settings.end(), extra.begin(), extra.end());
    const auto report = conformance({3, true, true}, settings);
    INFO(extra.front() << "\n" << summary(report));
    CHECK(report.passed());
  }
}

TEST_CASE("all KL terms are zero while online and target policies are identical") {
  mpo_test::MpoLearner l(mpo_test::two_task_env(), {3, true, true}, kSmall);
  const auto m = l.optimizer->step(mpo_test::random_batch(l.env, 4, 6, 3, 7));
  for (const char* kl : {"kl_mean", "kl_cov", "kl_controller", "kl_termination"}) CHECK(mpo_test::metric(m, kl) == 0.0);
  CHECK(mpo_test::metric(m, "option_entropy") > 0.0);
  CHECK(mpo_test::metric(m, "termination_rate") > 0.0);
  CHECK(mpo_test::metric(m, "termination_rate") < 1.0);
}

TEST_CASE("flat and mixture policies report zero for their absent components") {
  mpo_test::MpoLearner flat(mpo_test::two_task_env(), {1, false, false}, kSmall);
  const auto m = flat.optimizer->step(mpo_test::random_batch(flat.env, 3, 4, 1, 2));
  for (const char* name : {"kl_controller", "kl_termination", "dual_controller", "dual_termination", "option_entropy",
                           "termination_rate"})
    CHECK(mpo_test::metric(m, name) == 0.0);
  mpo_test::MpoLearner mixture(mpo_test::two_task_env(), {3, true, false}, kSmall);
  const auto mm = mixture.optimizer->step(mpo_test::random_batch(mixture.env, 3, 4, 3, 2));
  CHECK(mpo_test::metric(mm, "dual_controller") > 0.0);
  CHECK(mpo_test::metric(mm, "dual_termination") == 0.0);
}

TEST_CASE("trust regions: with large multipliers every KL stays within its tiny epsilon") {
  // The target never syncs during the test, so the KLs measure the accumulated
  // drift of 40 policy steps. With the multipliers started large (and their Adam
  // steps too small to shrink them meaningfully), every KL stays below its bound;
  // with near-zero multipliers the same steps break the bounds, so the
  // constraints, not the step size, keep the policy close. (Adam moves every
  // parameter by about the learning rate per step whatever the multiplier, which
  // sets a floor under the reachable KL: the learning rate is chosen below it.)
  const std::vector<std::string> bounds = {"epsilon_mu=5e-5", "epsilon_sigma=1e-5", "epsilon_alpha=5e-5",
                                           "epsilon_t=1e-5", "target_period=100000", "policy_learning_rate=1e-3"};
  auto run = [&](const std::string& dual) {
    std::vector<std::string> s = kSmall;
    s.insert(s.end(), bounds.begin(), bounds.end());
    for (const char* name : {"initial_dual_mean", "initial_dual_cov", "initial_dual_controller", "initial_dual_termination"})
      s.push_back(std::string(name) + "=" + dual);
    mpo_test::MpoLearner l(mpo_test::two_task_env(), {3, true, true}, s);
    const ho2::SegmentBatch batch = mpo_test::random_batch(l.env, 4, 8, 3, 11);
    ho2::Metrics m;
    std::vector<double> worst(4, 0.0);
    for (int i = 0; i < 41; ++i) {
      m = l.optimizer->step(batch);
      int k = 0;
      for (const char* kl : {"kl_mean", "kl_cov", "kl_controller", "kl_termination"})
        worst[k] = std::max(worst[k], mpo_test::metric(m, kl)), ++k;
    }
    return worst;
  };
  const std::vector<double> eps = {5e-5, 1e-5, 5e-5, 1e-5};
  const std::vector<double> held = run("1e5");
  const std::vector<double> free = run("1e-6");
  for (int k = 0; k < 4; ++k) {
    MESSAGE("component " << k << ": constrained " << held[k] << ", unconstrained " << free[k] << ", epsilon " << eps[k]);
    CHECK(held[k] <= eps[k] * 1.1);
    CHECK(free[k] > eps[k]);
  }
}

TEST_CASE("the temperature from the optimizer's dual steps matches a golden-section minimum of g(eta)") {
  // The optimizer's dual update: Adam (lr 1e-2) on the log-parameter p with
  // dg/dp = g'(eta) sigmoid(p), eta = softplus(p) + 1e-8 (update_duals).
  ho2::Rng rng(21);
  ho2::Matrix q(64, 20);
  for (Eigen::Index i = 0; i < q.size(); ++i) q.data()[i] = static_cast<float>(3.0 * rng.normal() + 0.5 * (i % 7));
  const std::vector<float> w(64, 1.0f / 64.0f);
  const double epsilon = 0.1;
  ho2::ParameterSet duals;
  ho2::Parameter& p = duals.add("dual.temperature", 1, 1);
  p.value(0, 0) = ho2::mpo::dual_log_param(10.0);
  ho2::Adam adam(duals, ho2::AdamOptions{1e-2});
  for (int i = 0; i < 6000; ++i) {
    const double pv = p.value(0, 0);
    p.grad(0, 0) = static_cast<float>(ho2::mpo::temperature_dual(q, w, ho2::mpo::dual_value(pv), epsilon).derivative *
                                      ho2::mpo::dual_slope(pv));
    adam.step();
    ho2::mpo::floor_duals(duals);
  }
  const double eta = ho2::mpo::dual_value(p.value(0, 0));

  auto g = [&](double e) { return ho2::mpo::temperature_dual(q, w, e, epsilon).value; };
  double lo = 1e-3, hi = 100.0;
  const double phi = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double a = hi - phi * (hi - lo), b = lo + phi * (hi - lo);
    (g(a) < g(b) ? hi : lo) = g(a) < g(b) ? b : a;
  }
  const double best = 0.5 * (lo + hi);
  INFO("adam eta " << eta << ", golden-section eta " << best);
  CHECK(eta == doctest::Approx(best).epsilon(0.02));
  CHECK(g(eta) == doctest::Approx(g(best)).epsilon(1e-4));
}

TEST_CASE("a resumed optimizer continues identically for several steps") {
  const ho2::EnvSpec env = mpo_test::two_task_env();
  mpo_test::MpoLearner a(env, {3, true, true}, kSmall, 5);
  const ho2::SegmentBatch b1 = mpo_test::random_batch(env, 3, 4, 3, 1), b2 = mpo_test::random_batch(env, 3, 4, 3, 2);
  a.optimizer->step(b1);
  std::stringstream state;
  a.optimizer->save(state);
  mpo_test::MpoLearner b(env, {3, true, true}, kSmall, 99);
  b.policy.parameters().copy_from(a.policy.parameters());
  b.optimizer->load(state);
  for (int i = 0; i < 3; ++i) {
    const auto ma = a.optimizer->step(i % 2 ? b1 : b2), mb = b.optimizer->step(i % 2 ? b1 : b2);
    for (std::size_t k = 0; k < ma.size(); ++k) CHECK(ma[k].second == mb[k].second);
  }
  // A stream of another shape (flat policy, fewer parameters) is rejected and
  // leaves the optimizer as it was.
  mpo_test::MpoLearner flat(env, {1, false, false}, kSmall, 5);
  std::stringstream flat_state;
  flat.optimizer->save(flat_state);
  std::stringstream before;
  b.optimizer->save(before);
  CHECK_THROWS_AS(b.optimizer->load(flat_state), ho2::SerializationError);
  std::stringstream after;
  b.optimizer->save(after);
  CHECK(before.str() == after.str());
}

TEST_CASE("a step gives the same result with one kernel thread and with two") {
  // With two threads the E-step sample blocks spread over the threads and the
  // critic and policy updates run side by side; every block draws from its own
  // stream, so nothing may depend on the thread count.
  const ho2::EnvSpec env = mpo_test::two_task_env();
  const ho2::SegmentBatch batch = mpo_test::random_batch(env, 3, 5, 3, 4);
  std::vector<ho2::Metrics> runs;
  for (int threads : {1, 2}) {
    ho2::set_num_threads(threads);
    mpo_test::MpoLearner l(env, {3, true, true}, kSmall, 11);
    l.optimizer->step(batch);
    runs.push_back(l.optimizer->step(batch));
  }
  ho2::set_num_threads(1);
  REQUIRE(runs[0].size() == runs[1].size());
  for (std::size_t k = 0; k < runs[0].size(); ++k) {
    INFO(runs[0][k].first);
    CHECK(runs[0][k].second == doctest::Approx(runs[1][k].second).epsilon(1e-5));
  }
}

// The E-step evaluates the target critic from each state's share of the first layer
// (computed once per state, BasicOptionCritic::state_share): the same Q as the whole
// critic on [observation, tanh(action), one-hot(option)], with options, several task
// heads, with hidden head layers and without (then the torso's last layer and the
// output are one linear_elu_head node), and every row of a state's samples using its
// share.
TEST_CASE("critic: Q from the state share equals Q on the whole input") {
 for (const std::vector<int>& head : {std::vector<int>{5}, std::vector<int>{}}) {
  CAPTURE(head.size());
  ho2::Rng rng(31);
  ho2::ParameterSetD params;
  const ho2::mpo::CriticShape shape{.observation_size = 4, .action_size = 2, .num_options = 3, .num_tasks = 2,
                                    .torso = {8, 6}, .head = head, .images = {}, .conv = {}};
  const ho2::mpo::BasicOptionCritic<double> critic(params, shape, rng);
  const int states = 3, samples = 4;  // sample-major: row j * states + s belongs to state s
  ho2::MatrixD obs(states, 4), action(states * samples, 2), tiled(states * samples, 4);
  for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = 2.0 * rng.uniform() - 1.0;
  for (Eigen::Index i = 0; i < action.size(); ++i) action.data()[i] = 3.0 * rng.uniform() - 1.5;
  std::vector<int> option, task, state;
  for (int j = 0; j < samples; ++j) {
    for (int s = 0; s < states; ++s) {
      tiled.row(j * states + s) = obs.row(s);
      option.push_back((j + s) % 3);
      task.push_back(s % 2);
      state.push_back(s);
    }
  }
  ho2::TapeD tape;
  tape.set_requires_grad(false);
  const ho2::MatrixD whole = tape.value(critic(tape.constant(tiled), tape.constant(action), option, task));
  const ho2::VarD share = ho2::gather_rows(critic.state_share(tape.constant(obs)), state);
  const ho2::MatrixD split = tape.value(critic.from_state_share(share, tape.constant(action), option, task));
  CHECK((split - whole).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(whole.col(0).maxCoeff() - whole.col(0).minCoeff() > 1e-3);  // the rows differ
  CHECK_THROWS_AS(critic.from_state_share(ho2::slice_rows(share, 0, 2), tape.constant(action), option, task),
                  std::invalid_argument);
 }
}

// Camera images reach the critic through its conv torso (HO2 paper, B.2): the state
// share (conv features computed once per state) gives the Q of the whole critic, Q
// depends on the pixels, and the conv parameters' gradients match finite differences.
TEST_CASE("critic with camera images: state share, pixel dependence and conv gradients") {
  ho2::EnvSpec env;
  env.groups = {{"proprio", 0, 2}};
  env.observation_size = 2;
  env.add_image("top", 5, 5, 3);
  ho2::Rng rng(7);
  ho2::ParameterSetD params;
  const ho2::mpo::CriticShape shape{.observation_size = 2, .action_size = 1, .num_options = 1, .num_tasks = 1,
                                    .torso = {6}, .head = {}, .images = ho2::stacked_images(env, {}),
                                    .conv = {{3, 2}, {3, 2}, {1, 1}}};
  const ho2::mpo::BasicOptionCritic<double> critic(params, shape, rng);
  REQUIRE(params.find("critic.conv.1.weight") != nullptr);
  const int states = 2, samples = 3;
  ho2::MatrixD obs(states, env.input_size()), action(states * samples, 1), tiled(states * samples, env.input_size());
  for (Eigen::Index i = 0; i < obs.size(); ++i) obs.data()[i] = rng.uniform();
  for (Eigen::Index i = 0; i < action.size(); ++i) action.data()[i] = 2.0 * rng.uniform() - 1.0;
  std::vector<int> option(states * samples, 0), task(states * samples, 0), state;
  for (int j = 0; j < samples; ++j)
    for (int s = 0; s < states; ++s) {
      tiled.row(j * states + s) = obs.row(s);
      state.push_back(s);
    }
  const auto q = [&](const ho2::MatrixD& input) {
    ho2::TapeD tape;
    tape.set_requires_grad(false);
    return ho2::MatrixD(tape.value(critic(tape.constant(input), tape.constant(action), option, task)));
  };
  const ho2::MatrixD whole = q(tiled);
  {
    ho2::TapeD tape;
    tape.set_requires_grad(false);
    const ho2::VarD share = ho2::gather_rows(critic.state_share(tape.constant(obs)), state);
    CHECK((tape.value(critic.from_state_share(share, tape.constant(action), option, task)) - whole)
              .cwiseAbs()
              .maxCoeff() < 1e-12);
  }
  ho2::MatrixD other_pixels = tiled;
  other_pixels.rightCols(75).setConstant(0.9);
  CHECK((q(other_pixels) - whole).cwiseAbs().maxCoeff() > 1e-6);

  ho2::TapeD tape;
  params.zero_grad();
  tape.backward(ho2::sum(critic(tape.constant(tiled), tape.constant(action), option, task)));
  for (const char* name : {"critic.conv.0.weight", "critic.conv.1.bias"}) {
    ho2::ParameterD& p = *params.find(name);
    for (Eigen::Index i = 0; i < p.value.size(); i += 2) {
      const double keep = p.value.data()[i], eps = 1e-6;
      p.value.data()[i] = keep + eps;
      const double up = q(tiled).sum();
      p.value.data()[i] = keep - eps;
      const double down = q(tiled).sum();
      p.value.data()[i] = keep;
      const double numeric = (up - down) / (2 * eps), analytic = p.grad.data()[i];
      CHECK(std::abs(numeric - analytic) <= 1e-7 + 1e-5 * std::max(std::abs(numeric), std::abs(analytic)));
    }
  }
}
