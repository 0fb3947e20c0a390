// option_math: values against direct formulas and gradients against finite
// differences, in double.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "../ad/gradcheck.hpp"
#include "brute_force.hpp"
#include "ho2/ad/ops.hpp"
#include "ho2/options/option_math.hpp"

namespace ho2 {

TEST_CASE("option_log_prob is the diagonal Gaussian log-density of every option and sample") {
  const int n = 3, k = 2, a = 2, samples = 4;
  Rng rng(1);
  const MatrixD mean = random_matrix(rng, n, k * a), stddev = random_matrix(rng, n, k * a, 0.2, 1.5),
                actions = random_matrix(rng, samples * n, a, -2, 2);
  TapeD tape;
  const VarD out = option_log_prob(tape.constant(mean), tape.constant(stddev), tape.constant(actions), k);
  REQUIRE(out.rows() == samples * n);
  REQUIRE(out.cols() == k);
  for (int j = 0; j < samples; ++j)
    for (int s = 0; s < n; ++s)
      for (int o = 0; o < k; ++o) {
        double want = 0;
        for (int d = 0; d < a; ++d) {
          const double mu = mean(s, o * a + d), sd = stddev(s, o * a + d), x = actions(j * n + s, d);
          want += -0.5 * std::pow((x - mu) / sd, 2) - std::log(sd) - 0.5 * std::log(2 * std::numbers::pi);
        }
        CHECK(tape.value(out)(j * n + s, o) == doctest::Approx(want).epsilon(1e-12));
      }
  CHECK_THROWS_AS(option_log_prob(tape.constant(mean), tape.constant(stddev), tape.constant(MatrixD::Zero(4, a)), k),
                  std::invalid_argument);
  CHECK_THROWS_AS(option_log_prob(tape.constant(mean), tape.constant(stddev), tape.constant(actions), 3),
                  std::invalid_argument);
}

TEST_CASE("option_log_prob gradients (mean, stddev, actions; sampled rows)") {
  const int n = 2, k = 2, a = 3, samples = 3;
  Rng rng(2);
  check_gradients(
      "option_log_prob",
      {random_matrix(rng, n, k * a), random_matrix(rng, n, k * a, 0.3, 1.2), random_matrix(rng, samples * n, a)},
      [&](TapeD&, std::span<const VarD> in) { return option_log_prob(in[0], in[1], in[2], k); });
}

TEST_CASE("log_transition is log[(1 - beta(o')) [o == o'] + beta(o') pi_C(o)]") {
  const int n = 4, k = 3;
  Rng rng(3);
  const MatrixD c = random_matrix(rng, n, k, -2, 2), x = random_matrix(rng, n, k, -3, 3);
  for (int terms = 0; terms <= 1; ++terms) {
    TapeD tape;
    OptionLogits<double> logits{k, tape.constant(c), std::nullopt};
    if (terms) logits.termination = tape.constant(x);
    const MatrixD m = tape.value(log_transition(tape, logits, n));
    REQUIRE(m.cols() == k * k);
    const std::vector<int> prev = {-1, 0, 2, 1};
    const MatrixD from = tape.value(log_transition_from(tape, logits, prev));
    for (int r = 0; r < n; ++r)
      for (int p = 0; p < k; ++p) {
        const double beta = terms ? 1.0 / (1.0 + std::exp(-x(r, p))) : 1.0;
        double total = 0;
        for (int o = 0; o < k; ++o) {
          const double want = (o == p ? 1.0 - beta : 0.0) + beta * test::softmax_entry(c, r, o);
          CHECK(std::exp(m(r, p * k + o)) == doctest::Approx(want).epsilon(1e-12));
          if (p == prev[r]) CHECK(from(r, o) == doctest::Approx(m(r, p * k + o)).epsilon(1e-12));
          if (prev[r] < 0) CHECK(std::exp(from(r, o)) == doctest::Approx(test::softmax_entry(c, r, o)).epsilon(1e-12));
          total += std::exp(m(r, p * k + o));
        }
        CHECK(total == doctest::Approx(1.0).epsilon(1e-12));
      }
  }
}

TEST_CASE("log_transition stays finite for saturated terminations") {
  TapeD tape;
  MatrixD c(1, 2), x(1, 2);
  c << 0.0, 0.0;
  x << 80.0, -80.0;  // beta(0) = 1 - 1e-35, beta(1) = 1e-35
  const OptionLogits<double> logits{2, tape.constant(c), tape.constant(x)};
  const MatrixD m = tape.value(log_transition(tape, logits, 1));
  CHECK(m.allFinite());
  CHECK(m(0, 3) == doctest::Approx(0.0).epsilon(1e-12));     // option 1 continues
  CHECK(m(0, 2) == doctest::Approx(-80.0 + std::log(0.5)));  // log beta(1) + log pi_C(0)
  const MatrixD lb = tape.value(log_termination(tape.constant(x)));
  const MatrixD l1b = tape.value(log_continuation(tape.constant(x)));
  CHECK(lb(0, 1) == doctest::Approx(-80.0));
  CHECK(l1b(0, 0) == doctest::Approx(-80.0));
}

TEST_CASE("log_transition gradients") {
  const int n = 3, k = 3;
  Rng rng(4);
  const std::vector<int> prev = {1, -1, 0};
  for (int terms = 0; terms <= 1; ++terms) {
    auto logits = [&](std::span<const VarD> in) {
      OptionLogits<double> l{k, in[0], std::nullopt};
      if (terms) l.termination = in[1];
      return l;
    };
    const std::vector<MatrixD> inputs = {random_matrix(rng, n, k, -2, 2), random_matrix(rng, n, k, -3, 3)};
    check_gradients("log_transition", inputs, [&](TapeD& tape, std::span<const VarD> in) {
      return add(log_transition(tape, logits(in), n), sum(in[1]) * 0.0);
    });
    check_gradients("log_transition_from", inputs, [&](TapeD& tape, std::span<const VarD> in) {
      return add(log_transition_from(tape, logits(in), prev), sum(in[1]) * 0.0);
    });
  }
}

TEST_CASE("controller_log_prob: log-softmax, a zero column for K == 1") {
  TapeD tape;
  MatrixD c(1, 2);
  c << 1.0, 3.0;
  const MatrixD lc = tape.value(controller_log_prob(tape, OptionLogits<double>{2, tape.constant(c), std::nullopt}, 1));
  CHECK(std::exp(lc(0, 1)) == doctest::Approx(test::softmax_entry(c, 0, 1)));
  const MatrixD flat = tape.value(controller_log_prob(tape, OptionLogits<double>{}, 5));
  CHECK(flat.rows() == 5);
  CHECK(flat.cols() == 1);
  CHECK(flat.isZero());
}

}  // namespace ho2
