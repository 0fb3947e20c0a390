// The fused option filter against brute-force enumeration (double, 1e-9), its
// switch-limit properties, and finite-difference gradients of the segment
// log-likelihood sum_t log sum_o alpha_t(o) pi_L(a_t | s_t, o).
#include <doctest/doctest.h>

#include "../ad/gradcheck.hpp"
#include "brute_force.hpp"
#include "ho2/ad/ops.hpp"
#include "ho2/options/option_filter.hpp"
#include "ho2/options/option_math.hpp"

namespace ho2 {
namespace {

struct RandomSegment {
  int steps, batch, k;
  MatrixD controller, termination, log_lik;
};

RandomSegment random_segment(std::uint64_t seed, int steps, int batch, int k) {
  Rng rng(seed);
  const int rows = steps * batch;
  // Wide logit ranges make some probabilities small, as trained policies do.
  return RandomSegment{steps,
                       batch,
                       k,
                       random_matrix(rng, rows, k, -2.0, 2.0),
                       random_matrix(rng, rows, k, -3.0, 3.0),
                       random_matrix(rng, rows, k, -4.0, 1.0)};
}

// The filter's posterior (probabilities) for the segment.
MatrixD filter_posterior(const RandomSegment& s, bool terminations, bool conditioning, int max_switches) {
  TapeD tape;
  OptionFilterInput<double> in;
  in.steps = s.steps;
  in.batch = s.batch;
  in.logits.num_options = s.k;
  in.logits.controller = tape.constant(s.controller);
  if (terminations) in.logits.termination = tape.constant(s.termination);
  if (conditioning) in.log_likelihood = tape.constant(s.log_lik);
  in.max_switches = max_switches;
  const VarD out = option_filter(tape, in);
  REQUIRE(out.rows() == s.steps * s.batch);
  REQUIRE(out.cols() == s.k);
  return tape.value(out).array().exp().matrix();
}

test::SegmentProbs probs(const RandomSegment& s, bool terminations, bool conditioning) {
  return test::probs_from_logs(s.steps, s.batch, s.controller, terminations ? &s.termination : nullptr,
                               conditioning ? &s.log_lik : nullptr);
}

}  // namespace

TEST_CASE("option filter equals brute-force enumeration over option sequences") {
  std::uint64_t seed = 1;
  for (int k = 1; k <= 3; ++k)
    for (int steps = 1; steps <= 4; ++steps)
      for (int terms = 0; terms <= 1; ++terms)
        for (int cond = 0; cond <= 1; ++cond) {
          const RandomSegment s = random_segment(seed++, steps, 2, k);
          const MatrixD got = filter_posterior(s, terms != 0, cond != 0, -1);
          const MatrixD want = test::brute_force_posterior(probs(s, terms != 0, cond != 0));
          INFO("K=" << k << " T=" << steps << " terminations=" << terms << " conditioning=" << cond);
          CHECK((got - want).cwiseAbs().maxCoeff() < 1e-9);
          CHECK((got.rowwise().sum().array() - 1.0).abs().maxCoeff() < 1e-12);
        }
}

TEST_CASE("limited switches equal their own brute force over (option, count) sequences") {
  std::uint64_t seed = 100;
  for (int k = 1; k <= 3; ++k)
    for (int steps = 1; steps <= 4; ++steps)
      for (int max_switches = 0; max_switches <= 3; ++max_switches)
        for (int cond = 0; cond <= 1; ++cond) {
          const RandomSegment s = random_segment(seed++, steps, 2, k);
          const MatrixD got = filter_posterior(s, true, cond != 0, max_switches);
          const MatrixD want = test::brute_force_limited_posterior(probs(s, true, cond != 0), max_switches);
          INFO("K=" << k << " T=" << steps << " max_switches=" << max_switches << " conditioning=" << cond);
          CHECK((got - want).cwiseAbs().maxCoeff() < 1e-9);
        }
}

TEST_CASE("a switch limit of at least T - 1 equals the unlimited recursion") {
  for (int steps = 1; steps <= 5; ++steps)
    for (int extra = 0; extra <= 2; ++extra) {
      const RandomSegment s = random_segment(200 + steps, steps, 3, 3);
      const MatrixD unlimited = filter_posterior(s, true, true, -1);
      CHECK((filter_posterior(s, true, true, steps - 1 + extra) - unlimited).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((filter_posterior(s, true, true, steps + extra) - unlimited).cwiseAbs().maxCoeff() < 1e-12);
    }
}

TEST_CASE("zero switches keep the first option: alpha_t ∝ pi_C(o | s_0) prod pi_L") {
  const RandomSegment s = random_segment(300, 4, 2, 3);
  const MatrixD got = filter_posterior(s, true, true, 0);
  const test::SegmentProbs p = probs(s, true, true);
  for (int b = 0; b < s.batch; ++b)
    for (int t = 0; t < s.steps; ++t) {
      std::vector<double> w(3);
      double total = 0;
      for (int o = 0; o < 3; ++o) {
        w[o] = p.controller(b, o);
        for (int tau = 1; tau <= t; ++tau)
          w[o] *= (1.0 - p.beta(tau * s.batch + b, o)) * p.lik((tau - 1) * s.batch + b, o);
        total += w[o];
      }
      for (int o = 0; o < 3; ++o) CHECK(got(t * s.batch + b, o) == doctest::Approx(w[o] / total).epsilon(1e-12));
    }
  // Without action conditioning and with near-certain continuation the prior stays put.
  RandomSegment sticky = s;
  sticky.termination.setConstant(-30.0);
  const MatrixD kept = filter_posterior(sticky, true, false, 0);
  for (int t = 1; t < s.steps; ++t)
    for (int b = 0; b < s.batch; ++b) CHECK((kept.row(t * s.batch + b) - kept.row(b)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("mixtures (no terminations) under a switch limit") {
  const RandomSegment s = random_segment(400, 3, 2, 3);
  // beta == 1 switches every step: T - 1 switches are needed and then suffice.
  CHECK((filter_posterior(s, false, true, 2) - filter_posterior(s, false, true, -1)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK_THROWS_AS(filter_posterior(s, false, true, 1), std::invalid_argument);
  // One option has nothing to switch to: any limit gives p(o = 0) = 1.
  const RandomSegment flat = random_segment(401, 3, 2, 1);
  CHECK(filter_posterior(flat, false, true, 0).isOnes());
}

TEST_CASE("option filter rejects inconsistent inputs") {
  TapeD tape;
  OptionFilterInput<double> in;
  in.steps = 2;
  in.batch = 3;
  in.logits.num_options = 2;
  CHECK_THROWS_AS(option_filter(tape, in), std::invalid_argument);  // K = 2 without controller
  in.logits.controller = tape.constant(MatrixD::Zero(5, 2));
  CHECK_THROWS_AS(option_filter(tape, in), std::invalid_argument);  // 5 rows for 2 x 3
  in.logits.controller = tape.constant(MatrixD::Zero(6, 2));
  in.log_likelihood = tape.constant(MatrixD::Zero(6, 3));
  CHECK_THROWS_AS(option_filter(tape, in), std::invalid_argument);
}

TEST_CASE("segment log-likelihood gradients through the filter match finite differences") {
  // Inputs: controller logits, termination logits, option means, log stddevs; the
  // replayed actions are constants. Loss terms: log sum_o alpha_t(o) pi_L(a_t | s_t, o).
  const int steps = 3, batch = 2, k = 3, a = 2, rows = steps * batch;
  Rng rng(7);
  const MatrixD actions = random_matrix(rng, rows, a, -1.0, 1.0);
  for (int max_switches : {-1, 0, 1})
    for (int cond = 0; cond <= 1; ++cond)
      for (int terms = 0; terms <= 1; ++terms) {
        if (terms == 0 && max_switches >= 0 && max_switches < steps - 1) continue;
        const GradFn f = [&](TapeD& tape, std::span<const VarD> in) {
          const VarD stddev = exp(in[3]);
          const VarD loglik = option_log_prob(in[2], stddev, tape.constant(actions), k);
          OptionFilterInput<double> fi;
          fi.steps = steps;
          fi.batch = batch;
          fi.logits.num_options = k;
          fi.logits.controller = in[0];
          if (terms) fi.logits.termination = in[1];
          if (cond) fi.log_likelihood = loglik;
          fi.max_switches = max_switches;
          const VarD alpha = option_filter(tape, fi);
          // Keep the unused termination input on the tape with a zero-weight term.
          return add(logsumexp(alpha + loglik, Axis::Cols), sum(in[1]) * 0.0);
        };
        INFO("max_switches=" << max_switches << " conditioning=" << cond << " terminations=" << terms);
        check_gradients("option_filter",
                        {random_matrix(rng, rows, k, -2, 2), random_matrix(rng, rows, k, -2, 2),
                         random_matrix(rng, rows, k * a, -1, 1), random_matrix(rng, rows, k * a, -1, 0)},
                        f);
      }
}

}  // namespace ho2
