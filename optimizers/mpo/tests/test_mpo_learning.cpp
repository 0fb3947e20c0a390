// MpoOptimizer as a learner: on a two-task contextual bandit (one-step segments
// that terminate, so Q(s, a) is the reward itself) the E-step and M-step together
// must move the policy's mean onto each task's best action. This isolates the
// policy improvement of HO2 paper C.1/C.2 from the runtime and from bootstrapping.
#include <doctest/doctest.h>

#include <array>
#include <cmath>

#include "learner_fixture.hpp"

namespace {

// Task m's best action; the reward is -||a - best_m||^2 for every task (all task
// rewards are reported, as the runtime's replay does).
constexpr std::array<std::array<float, 2>, 2> kBest = {{{0.5f, -0.5f}, {-0.4f, 0.6f}}};

ho2::SegmentBatch on_policy_batch(mpo_test::MpoLearner& learner, int B, ho2::Rng& rng) {
  const ho2::EnvSpec& env = learner.env;
  ho2::SegmentBatch b;
  b.steps = 1;
  b.batch = B;
  b.observations.setZero(2 * B, env.observation_size);
  b.tasks.resize(static_cast<std::size_t>(B));
  for (int i = 0; i < B; ++i) {
    const int task = i % 2;
    b.tasks[static_cast<std::size_t>(i)] = task;
    for (int r : {i, B + i}) {
      for (int c = 0; c < 3; ++c) b.observations(r, c) = static_cast<float>(rng.normal());
      b.observations(r, 3 + task) = 1.0f;
    }
  }
  ho2::Tape tape;
  tape.set_requires_grad(false);
  const ho2::Matrix first = b.observations.topRows(B);
  const ho2::PolicyOutput out = learner.policy.forward(tape, first, b.tasks);
  const ho2::Matrix& mean = tape.value(out.mean);
  const ho2::Matrix& stddev = tape.value(out.stddev);
  b.actions.resize(B, 2);
  b.rewards.resize(B, 2);
  for (int i = 0; i < B; ++i) {
    for (int d = 0; d < 2; ++d) b.actions(i, d) = mean(i, d) + stddev(i, d) * static_cast<float>(rng.normal());
    for (int m = 0; m < 2; ++m) {
      const float dx = b.actions(i, 0) - kBest[m][0], dy = b.actions(i, 1) - kBest[m][1];
      b.rewards(i, m) = -(dx * dx + dy * dy);
    }
  }
  b.options.assign(static_cast<std::size_t>(B), 0);
  b.discounts.assign(static_cast<std::size_t>(B), 0.0f);
  b.valid.assign(static_cast<std::size_t>(B), 1.0f);
  return b;
}

}  // namespace

TEST_CASE("mpo moves a flat policy's mean onto each task's best action on a contextual bandit") {
  mpo_test::MpoLearner learner(mpo_test::two_task_env(), mpo_test::PolicyKind{1, false, false},
                               {"critic_torso=[64, 64]", "action_samples=20", "epsilon_mu=0.05", "epsilon_sigma=1e-3",
                                "initial_temperature=1.0", "target_period=20", "policy_learning_rate=1e-3", "critic_learning_rate=1e-3", "initial_dual_mean=1.0", "initial_dual_cov=10.0"});
  ho2::Rng rng(7);
  for (int step = 0; step < 1500; ++step) learner.optimizer->step(on_policy_batch(learner, 64, rng));

  ho2::Rng probe(99);
  const ho2::SegmentBatch test = on_policy_batch(learner, 200, probe);
  ho2::Tape tape;
  tape.set_requires_grad(false);
  const ho2::Matrix first = test.observations.topRows(200);
  const ho2::PolicyOutput out = learner.policy.forward(tape, first, test.tasks);
  const ho2::Matrix& mean = tape.value(out.mean);
  std::array<double, 2> error{};
  for (int i = 0; i < 200; ++i) {
    const int m = test.tasks[static_cast<std::size_t>(i)];
    error[m] += std::hypot(mean(i, 0) - kBest[m][0], mean(i, 1) - kBest[m][1]) / 100.0;
  }
  INFO("mean distance to the best action: task 0 " << error[0] << ", task 1 " << error[1]);
  CHECK(error[0] < 0.1);
  CHECK(error[1] < 0.1);
}
