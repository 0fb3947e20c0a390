// The forward engine as the learner uses it (float, through SegmentInput) against
// the brute-force posterior, with and without action conditioning.
#include <doctest/doctest.h>

#include "../../../tests/inference/random_policy.hpp"
#include "../forward_inference.hpp"

namespace ho2 {

namespace {
ForwardInference make_forward(bool conditioning) {
  Settings s("inference");
  s.set("action_conditioning", conditioning);
  return ForwardInference(s);
}
}  // namespace

TEST_CASE("forward engine equals brute force for options, mixtures and K == 1") {
  for (int conditioning = 0; conditioning <= 1; ++conditioning)
    for (int k = 1; k <= 3; ++k)
      for (int terms = 0; terms <= 1; ++terms) {
        const test::RandomPolicySegment seg = test::random_policy_segment(10 + k, 4, 3, k, 2, terms != 0);
        ForwardInference engine = make_forward(conditioning != 0);
        Tape tape;
        const PolicyOutput out = seg.output(tape);
        const SegmentInput in{seg.steps, seg.batch, &out, &seg.actions, seg.executed, nullptr};
        const Var post = engine.log_posterior(tape, in);
        REQUIRE(post.rows() == 12);
        REQUIRE(post.cols() == k);
        const MatrixD want = test::brute_force_posterior(seg.probs(conditioning != 0));
        INFO("K=" << k << " terminations=" << terms << " conditioning=" << conditioning);
        CHECK((tape.value(post).cast<double>().array().exp().matrix() - want).cwiseAbs().maxCoeff() < 1e-5);
      }
}

TEST_CASE("forward engine needs actions only with action conditioning") {
  const test::RandomPolicySegment seg = test::random_policy_segment(1, 2, 2, 2, 1, true);
  Tape tape;
  const PolicyOutput out = seg.output(tape);
  const SegmentInput no_actions{seg.steps, seg.batch, &out, nullptr, {}, nullptr};
  CHECK_THROWS_AS(make_forward(true).log_posterior(tape, no_actions), std::invalid_argument);
  CHECK_NOTHROW(make_forward(false).log_posterior(tape, no_actions));
  const SegmentInput wrong_rows{3, seg.batch, &out, &seg.actions, {}, nullptr};
  CHECK_THROWS_AS(make_forward(true).log_posterior(tape, wrong_rows), std::invalid_argument);
}

TEST_CASE("forward engine act keeps an option that never terminates") {
  ForwardInference engine = make_forward(true);
  Rng rng(3);
  OptionState state;
  const std::array<float, 2> probs = {0.5f, 0.5f}, never = {0.f, 0.f};
  const int first = engine.act(state, probs, never, rng);
  for (int i = 0; i < 10; ++i) CHECK(engine.act(state, probs, never, rng) == first);
}

}  // namespace ho2
