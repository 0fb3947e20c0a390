// The MPO algebra in double: temperature dual (HO2 paper, Eq. 15), E-step weights, the
// trust-region KLs of Eq. 16 and the sampled log-likelihood of C.2.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "ho2/rng.hpp"
#include "../temperature.hpp"
#include "../trust_region.hpp"

namespace {

using ho2::MatrixD;
using ho2::TapeD;

MatrixD random_matrix(ho2::Rng& rng, int rows, int cols, double scale, double offset = 0) {
  MatrixD m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = offset + scale * rng.normal();
  return m;
}

MatrixD positive_matrix(ho2::Rng& rng, int rows, int cols) {
  MatrixD m = random_matrix(rng, rows, cols, 0.3);
  return m.array().exp().matrix();
}

}  // namespace

TEST_CASE("temperature dual: closed-form derivative matches a central difference") {
  ho2::Rng rng(3);
  const MatrixD q = random_matrix(rng, 7, 20, 2.0, 1.0);
  const std::vector<float> w(7, 1.0f / 7.0f);
  for (double eta : {0.05, 0.3, 1.0, 4.0}) {
    const double h = 1e-6 * eta;
    const double up = ho2::mpo::temperature_dual(q, w, eta + h, 0.1).value;
    const double down = ho2::mpo::temperature_dual(q, w, eta - h, 0.1).value;
    CHECK(ho2::mpo::temperature_dual(q, w, eta, 0.1).derivative == doctest::Approx((up - down) / (2 * h)).epsilon(1e-5));
  }
}

TEST_CASE("temperature dual: rows with zero weight are ignored") {
  ho2::Rng rng(4);
  MatrixD q = random_matrix(rng, 4, 5, 1.0);
  const std::vector<float> w = {0.5f, 0.0f, 0.5f, 0.0f};
  const double before = ho2::mpo::temperature_dual(q, w, 0.7, 0.1).value;
  q.row(1).setConstant(1e6);
  q.row(3).setConstant(-1e6);
  CHECK(ho2::mpo::temperature_dual(q, w, 0.7, 0.1).value == doctest::Approx(before));
}

TEST_CASE("E-step weights are a softmax per state that sums to one") {
  ho2::Rng rng(5);
  const MatrixD q = random_matrix(rng, 6, 20, 50.0);  // large Q: the max shift matters
  const std::vector<double> eta = {0.01, 0.1, 1.0, 10.0, 100.0, 0.5};
  MatrixD w;
  ho2::mpo::sample_weights(q, eta, w);
  for (int r = 0; r < 6; ++r) {
    CHECK(w.row(r).sum() == doctest::Approx(1.0));
    CHECK(w.row(r).minCoeff() >= 0.0);
    // ratios follow exp((q_i - q_j) / eta) where neither weight underflowed
    if (w(r, 0) > 1e-200 && w(r, 1) > 1e-200)
      CHECK(std::log(w(r, 0) / w(r, 1)) == doctest::Approx((q(r, 0) - q(r, 1)) / eta[r]).epsilon(1e-6));
  }
}

TEST_CASE("trust-region KLs vanish for identical online and target outputs") {
  ho2::Rng rng(6);
  const int R = 5, K = 3, A = 2;
  TapeD tape;
  auto m = tape.constant(random_matrix(rng, R, K * A, 1.0));
  auto s = tape.constant(positive_matrix(rng, R, K * A));
  auto lg = tape.constant(random_matrix(rng, R, K, 1.0));
  CHECK(tape.value(ho2::mpo::gaussian_mean_kl(m, m, s, K)).cwiseAbs().maxCoeff() == doctest::Approx(0.0));
  CHECK(tape.value(ho2::mpo::gaussian_cov_kl(m, s, s, K)).cwiseAbs().maxCoeff() == doctest::Approx(0.0));
  CHECK(tape.value(ho2::mpo::categorical_kl(lg, lg)).cwiseAbs().maxCoeff() == doctest::Approx(0.0));
  CHECK(tape.value(ho2::mpo::bernoulli_kl(lg, lg)).cwiseAbs().maxCoeff() == doctest::Approx(0.0));
}

TEST_CASE("decoupled Gaussian KL parts match their closed forms, averaged over options") {
  // Target N(m0, s0), online N(m1, s1), two options with the same numbers:
  // mean part 1/2 (m1 - m0)^2 / s0^2, covariance part log(s1/s0) + s0^2 / (2 s1^2) - 1/2.
  TapeD tape;
  MatrixD m1(1, 2), m0(1, 2), s1(1, 2), s0(1, 2);
  m1 << 0.4, 0.4;
  m0 << -0.1, -0.1;
  s1 << 0.7, 0.7;
  s0 << 1.3, 1.3;
  const double mean_part = tape.value(ho2::mpo::gaussian_mean_kl(tape.constant(m1), tape.constant(m0), tape.constant(s0), 2))(0, 0);
  const double cov_part = tape.value(ho2::mpo::gaussian_cov_kl(tape.constant(m0), tape.constant(s1), tape.constant(s0), 2))(0, 0);
  CHECK(mean_part == doctest::Approx(0.5 * 0.25 / 1.69));
  CHECK(cov_part == doctest::Approx(std::log(0.7 / 1.3) + 1.69 / (2 * 0.49) - 0.5));
}

TEST_CASE("categorical and Bernoulli KLs are KL(target || online) and non-negative") {
  ho2::Rng rng(7);
  TapeD tape;
  const int R = 4, K = 3;
  const MatrixD a = random_matrix(rng, R, K, 1.5), b = random_matrix(rng, R, K, 1.5);  // online a, target b
  auto normalise = [](MatrixD x) {
    for (int r = 0; r < x.rows(); ++r) x.row(r).array() -= std::log(x.row(r).array().exp().sum());
    return x;
  };
  const MatrixD la = normalise(a), lb = normalise(b);
  const MatrixD cat = tape.value(ho2::mpo::categorical_kl(tape.constant(la), tape.constant(lb)));
  const MatrixD ber = tape.value(ho2::mpo::bernoulli_kl(tape.constant(a), tape.constant(b)));
  for (int r = 0; r < R; ++r) {
    double c = 0, e = 0;
    for (int k = 0; k < K; ++k) {
      c += std::exp(lb(r, k)) * (lb(r, k) - la(r, k));
      const double p = 1 / (1 + std::exp(-b(r, k))), q = 1 / (1 + std::exp(-a(r, k)));
      e += (p * std::log(p / q) + (1 - p) * std::log((1 - p) / (1 - q))) / K;
    }
    CHECK(cat(r, 0) == doctest::Approx(c));
    CHECK(ber(r, 0) == doctest::Approx(e));
    CHECK(cat(r, 0) >= 0);
    CHECK(ber(r, 0) >= 0);
  }
}
