// The limited-switches engine (float, through SegmentInput) against its
// (option, count) brute force, and its acting limit.
#include <doctest/doctest.h>

#include "../../../tests/inference/random_policy.hpp"
#include "../limited_switches_inference.hpp"

namespace ho2 {

namespace {
LimitedSwitchesInference make_limited(int max_switches, int window, bool conditioning) {
  Settings s("inference");
  s.set("max_switches", std::int64_t{max_switches});
  s.set("window", std::int64_t{window});
  s.set("action_conditioning", conditioning);
  return LimitedSwitchesInference(s);
}
}  // namespace

TEST_CASE("limited switches engine equals its brute force") {
  for (int max_switches = 0; max_switches <= 4; ++max_switches)
    for (int conditioning = 0; conditioning <= 1; ++conditioning) {
      const test::RandomPolicySegment seg = test::random_policy_segment(20 + max_switches, 4, 2, 3, 2, true);
      LimitedSwitchesInference engine = make_limited(max_switches, 8, conditioning != 0);
      Tape tape;
      const PolicyOutput out = seg.output(tape);
      const SegmentInput in{seg.steps, seg.batch, &out, &seg.actions, seg.executed, nullptr};
      const Var post = engine.log_posterior(tape, in);
      const MatrixD want = test::brute_force_limited_posterior(seg.probs(conditioning != 0), max_switches);
      INFO("max_switches=" << max_switches << " conditioning=" << conditioning);
      CHECK((tape.value(post).cast<double>().array().exp().matrix() - want).cwiseAbs().maxCoeff() < 1e-5);
    }
}

TEST_CASE("limited switches act: never more than max_switches terminations per window") {
  LimitedSwitchesInference engine = make_limited(2, 8, true);
  Rng rng(5);
  OptionState state;
  const std::array<float, 4> probs = {0.25f, 0.25f, 0.25f, 0.25f}, beta = {0.9f, 0.9f, 0.9f, 0.9f};
  int previous = -1, changes = 0;
  for (int step = 0; step < 80; ++step) {
    if (step % 8 == 0) changes = 0;
    const int o = engine.act(state, probs, beta, rng);
    CHECK(o >= 0);
    CHECK(o < 4);
    if (step % 8 != 0 && o != previous) ++changes;
    CHECK(changes <= 2);
    CHECK(state.switches <= 2);
    previous = o;
  }
}

}  // namespace ho2
