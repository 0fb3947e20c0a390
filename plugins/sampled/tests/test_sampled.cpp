// The sampled-options engine: Eq. 2 given the executed options, fresh chains,
// gradients that reach only the current step.
#include <doctest/doctest.h>

#include "../../../tests/ad/gradcheck.hpp"
#include "../../../tests/inference/random_policy.hpp"
#include "../sampled_inference.hpp"

namespace ho2 {

namespace {
SampledInference make_sampled(const char* source) {
  Settings s("inference");
  s.set("source", std::string(source));
  return SampledInference(s);
}
}  // namespace

TEST_CASE("executed options reproduce Eq. 2: log pi_H(o_t | s_t, o_{t-1}), log pi_C at t = 0") {
  for (int terms = 0; terms <= 1; ++terms) {
    const test::RandomPolicySegment seg = test::random_policy_segment(3, 4, 3, 3, 2, terms != 0);
    SampledInference engine = make_sampled("executed");
    Tape tape;
    const PolicyOutput out = seg.output(tape);
    const SegmentInput in{seg.steps, seg.batch, &out, &seg.actions, seg.executed, nullptr};
    const Matrix post = tape.value(engine.log_posterior(tape, in));
    const test::SegmentProbs p = seg.probs(false);
    for (int r = 0; r < 12; ++r)
      for (int o = 0; o < 3; ++o) {
        double want = p.controller(r, o);
        if (r >= seg.batch) {
          const int prev = seg.executed[static_cast<std::size_t>(r - seg.batch)];
          want = (o == prev ? 1.0 - p.beta(r, prev) : 0.0) + p.beta(r, prev) * p.controller(r, o);
        }
        CHECK(std::exp(double(post(r, o))) == doctest::Approx(want).epsilon(1e-5));
      }
  }
}

TEST_CASE("executed source rejects missing or out-of-range options") {
  const test::RandomPolicySegment seg = test::random_policy_segment(4, 2, 2, 2, 1, true);
  SampledInference engine = make_sampled("executed");
  Tape tape;
  const PolicyOutput out = seg.output(tape);
  CHECK_THROWS_AS(engine.log_posterior(tape, SegmentInput{2, 2, &out, nullptr, {}, nullptr}), std::invalid_argument);
  const std::vector<int> bad = {0, 1, 2, 0};
  CHECK_THROWS_AS(engine.log_posterior(tape, SegmentInput{2, 2, &out, nullptr, bad, nullptr}), std::invalid_argument);
  Settings s("inference");
  s.set("source", std::string("buffer"));
  CHECK_THROWS_AS(SampledInference{s}, std::invalid_argument);
}

TEST_CASE("fresh chains: deterministic for a seed, persistent when nothing terminates") {
  test::RandomPolicySegment seg = test::random_policy_segment(5, 6, 4, 3, 1, true);
  SampledInference engine = make_sampled("fresh");
  auto run = [&](std::uint64_t seed) {
    Tape tape;
    Rng rng(seed);
    const PolicyOutput out = seg.output(tape);
    return Matrix(tape.value(engine.log_posterior(tape, SegmentInput{6, 4, &out, nullptr, {}, &rng})));
  };
  CHECK(run(1) == run(1));
  Tape tape;
  const PolicyOutput out = seg.output(tape);
  CHECK_THROWS_AS(engine.log_posterior(tape, SegmentInput{6, 4, &out, nullptr, {}, nullptr}), std::invalid_argument);

  seg.termination.setConstant(-40.f);
  Rng rng(2);
  const OptionLogits<float> logits = option_logits(seg.output(tape));
  const std::vector<int> chain = sample_option_chain(logits, 6, 4, rng);
  for (int t = 1; t < 6; ++t)
    for (int b = 0; b < 4; ++b) CHECK(chain[static_cast<std::size_t>(t * 4 + b)] == chain[static_cast<std::size_t>(b)]);
}

TEST_CASE("sampled posterior gradients: finite differences, current step only") {
  const int steps = 3, batch = 2, k = 3, rows = steps * batch;
  const std::vector<int> options = {0, 2, 1, 1, 2, 0};
  Rng rng(6);
  const std::vector<MatrixD> inputs = {random_matrix(rng, rows, k, -2, 2), random_matrix(rng, rows, k, -3, 3)};
  check_gradients("sampled_log_posterior", inputs, [&](TapeD& tape, std::span<const VarD> in) {
    return sampled_log_posterior(tape, OptionLogits<double>{k, in[0], in[1]}, steps, batch, options);
  });
  // d(row t) / d(logits of other rows) == 0: no gradient through earlier steps.
  ParameterD c{"c", inputs[0], MatrixD()}, x{"x", inputs[1], MatrixD()};
  TapeD tape;
  const VarD post =
      sampled_log_posterior(tape, OptionLogits<double>{k, tape.param(c), tape.param(x)}, steps, batch, options);
  tape.backward(sum(slice_rows(post, 2 * batch, batch)));
  CHECK(c.grad.topRows(2 * batch).isZero());
  CHECK(x.grad.topRows(2 * batch).isZero());
  CHECK_FALSE(x.grad.bottomRows(batch).isZero());
}

}  // namespace ho2
