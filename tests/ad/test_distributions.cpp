// Distributions: closed forms, Monte-Carlo KLs, sampling statistics, gradients.
#include "gradcheck.hpp"

#include "ho2/ad/distributions.hpp"

#include <cmath>
#include <numbers>

namespace ho2 {
namespace {

double normal_log_pdf(double x, double mu, double sigma) {
  const double z = (x - mu) / sigma;
  return -0.5 * z * z - std::log(sigma) - 0.5 * std::log(2.0 * std::numbers::pi);
}

TEST_CASE("DiagGaussian: log_prob and entropy against closed forms") {
  TapeD tape;
  MatrixD mu(2, 2), sd(2, 2), x(2, 2);
  mu << 0.5, -1.0, 2.0, 0.0;
  sd << 1.5, 0.3, 0.7, 2.0;
  x << 0.0, -0.8, 3.0, 1.0;
  const DiagGaussianD g{tape.constant(mu), tape.constant(sd)};
  const MatrixD lp = tape.value(g.log_prob(tape.constant(x)));
  const MatrixD h = tape.value(g.entropy());
  for (int r = 0; r < 2; ++r) {
    CHECK(lp(r, 0) == doctest::Approx(normal_log_pdf(x(r, 0), mu(r, 0), sd(r, 0)) + normal_log_pdf(x(r, 1), mu(r, 1), sd(r, 1))));
    CHECK(h(r, 0) == doctest::Approx(std::log(sd(r, 0) * sd(r, 1)) + std::log(2 * std::numbers::pi * std::numbers::e)));
  }
}

TEST_CASE("DiagGaussian: sampling statistics and reparameterisation") {
  Rng rng(31);
  TapeD tape;
  const int n = 20000;
  MatrixD mu(n, 2), sd(n, 2);
  mu.col(0).setConstant(1.5);
  mu.col(1).setConstant(-2.0);
  sd.col(0).setConstant(0.5);
  sd.col(1).setConstant(3.0);
  const DiagGaussianD g{tape.constant(mu), tape.constant(sd)};
  const MatrixD s = g.sample(rng);
  for (int d = 0; d < 2; ++d) {
    const double m = s.col(d).mean();
    const double var = (s.col(d).array() - m).square().sum() / (n - 1);
    CHECK(m == doctest::Approx(mu(0, d)).epsilon(0.03));
    CHECK(var == doctest::Approx(sd(0, d) * sd(0, d)).epsilon(0.05));
  }
  // rsample: d sample / d mean = 1, d sample / d stddev = eps = (sample - mean) / stddev.
  ParameterD pm{"m", MatrixD::Constant(3, 2, 0.2), {}}, ps{"s", MatrixD::Constant(3, 2, 0.7), {}};
  TapeD t2;
  const DiagGaussianD q{t2.param(pm), t2.param(ps)};
  const VarD r = q.rsample(rng);
  const MatrixD eps = (t2.value(r).array() - 0.2) / 0.7;
  t2.backward(sum(r));
  CHECK(pm.grad.isOnes());
  CHECK((ps.grad - eps).norm() < 1e-12);
}

TEST_CASE("DiagGaussian: KL closed form against Monte Carlo, decoupled parts") {
  Rng rng(32);
  TapeD tape;
  const int n = 200000;
  MatrixD pm = MatrixD::Zero(1, 2), ps(1, 2), qm(1, 2), qs(1, 2);
  pm << 0.3, -0.2;
  ps << 0.8, 1.2;
  qm << -0.1, 0.4;
  qs << 1.1, 0.9;
  const DiagGaussianD p{tape.constant(pm), tape.constant(ps)}, q{tape.constant(qm), tape.constant(qs)};
  const double kl_closed = tape.value(kl(p, q))(0, 0);
  double mc = 0;
  for (int i = 0; i < n; ++i) {
    double lp = 0, lq = 0;
    for (int d = 0; d < 2; ++d) {
      const double x = pm(0, d) + ps(0, d) * rng.normal();
      lp += normal_log_pdf(x, pm(0, d), ps(0, d));
      lq += normal_log_pdf(x, qm(0, d), qs(0, d));
    }
    mc += (lp - lq) / n;
  }
  CHECK(kl_closed == doctest::Approx(mc).epsilon(0.03));
  CHECK(tape.value(kl(p, p))(0, 0) == doctest::Approx(0.0));
  // Decoupled parts (old = p, new = q) against their closed forms.
  const double kl_mean = tape.value(decoupled_kl_mean(p, q))(0, 0);
  const double kl_cov = tape.value(decoupled_kl_cov(p, q))(0, 0);
  double expect_mean = 0, expect_cov = 0;
  for (int d = 0; d < 2; ++d) {
    expect_mean += 0.5 * std::pow(qm(0, d) - pm(0, d), 2) / (ps(0, d) * ps(0, d));
    expect_cov += 0.5 * (ps(0, d) * ps(0, d) / (qs(0, d) * qs(0, d)) - 1 + 2 * std::log(qs(0, d) / ps(0, d)));
  }
  CHECK(kl_mean == doctest::Approx(expect_mean));
  CHECK(kl_cov == doctest::Approx(expect_cov));
  // The mean part is symmetric in its arguments' means.
  const DiagGaussianD q_old_cov{tape.constant(qm), tape.constant(ps)};
  CHECK(kl_mean == doctest::Approx(tape.value(kl(q_old_cov, p))(0, 0)));
}

TEST_CASE("Categorical: log_prob, entropy, KL, sampling") {
  Rng rng(33);
  TapeD tape;
  MatrixD logits(2, 3);
  logits << 0.0, 1.0, -1.0, 2.0, 2.0, 2.0;
  const CategoricalD c(tape.constant(logits));
  const MatrixD p = tape.value(c.probs());
  const double z = 1 + std::exp(1.0) + std::exp(-1.0);
  CHECK(p(0, 1) == doctest::Approx(std::exp(1.0) / z));
  const std::vector<int> idx{2, 1};
  const MatrixD lp = tape.value(c.log_prob(idx));
  CHECK(lp(0, 0) == doctest::Approx(-1.0 - std::log(z)));
  CHECK(lp(1, 0) == doctest::Approx(-std::log(3.0)));
  const MatrixD h = tape.value(c.entropy());
  CHECK(h(1, 0) == doctest::Approx(std::log(3.0)));
  CHECK(h(0, 0) == doctest::Approx(-(p.row(0).array() * p.row(0).array().log()).sum()));
  // KL against Monte Carlo with samples drawn from p.
  MatrixD other(2, 3);
  other << 1.0, 0.0, 0.5, -1.0, 0.0, 1.0;
  const CategoricalD q(tape.constant(other));
  const MatrixD kl_closed = tape.value(kl(c, q));
  const MatrixD lq = tape.value(q.log_probs), lpp = tape.value(c.log_probs);
  const int n = 100000;
  MatrixD mc = MatrixD::Zero(2, 1), counts = MatrixD::Zero(2, 3);
  for (int i = 0; i < n; ++i) {
    const std::vector<int> s = c.sample(rng);
    for (int r = 0; r < 2; ++r) {
      mc(r, 0) += (lpp(r, s[r]) - lq(r, s[r])) / n;
      counts(r, s[r]) += 1.0 / n;
    }
  }
  CHECK(kl_closed(0, 0) == doctest::Approx(mc(0, 0)).epsilon(0.05));
  CHECK(kl_closed(1, 0) == doctest::Approx(mc(1, 0)).epsilon(0.05));
  CHECK((counts - p).cwiseAbs().maxCoeff() < 0.01);
}

TEST_CASE("Bernoulli: log_prob, entropy, KL, sampling") {
  Rng rng(34);
  TapeD tape;
  MatrixD logits(1, 3), x(1, 3);
  logits << -2.0, 0.0, 3.0;
  x << 1, 0, 1;
  const BernoulliD b{tape.constant(logits)};
  const MatrixD p = tape.value(b.probs());
  const MatrixD lp = tape.value(b.log_prob(tape.constant(x)));
  for (int k = 0; k < 3; ++k) {
    const double pk = 1 / (1 + std::exp(-logits(0, k)));
    CHECK(p(0, k) == doctest::Approx(pk));
    CHECK(lp(0, k) == doctest::Approx(x(0, k) == 1 ? std::log(pk) : std::log(1 - pk)));
  }
  const MatrixD h = tape.value(b.entropy());
  CHECK(h(0, 1) == doctest::Approx(std::log(2.0)));
  MatrixD other(1, 3);
  other << 0.5, -1.0, 1.0;
  const BernoulliD q{tape.constant(other)};
  const MatrixD k = tape.value(kl(b, q));
  for (int j = 0; j < 3; ++j) {
    const double pp = p(0, j), qq = 1 / (1 + std::exp(-other(0, j)));
    CHECK(k(0, j) == doctest::Approx(pp * std::log(pp / qq) + (1 - pp) * std::log((1 - pp) / (1 - qq))));
  }
  MatrixD mean = MatrixD::Zero(1, 3);
  const int n = 50000;
  for (int i = 0; i < n; ++i) mean += b.sample(rng) / n;
  CHECK((mean - p).cwiseAbs().maxCoeff() < 0.01);
}

TEST_CASE("distributions: gradients of log_prob, entropy and KLs") {
  Rng rng(35);
  for (int rows : {1, 3}) {
    const MatrixD m1 = random_matrix(rng, rows, 2), m2 = random_matrix(rng, rows, 2);
    const MatrixD s1 = random_matrix(rng, rows, 2, 0.5, 1.5), s2 = random_matrix(rng, rows, 2, 0.5, 1.5);
    const MatrixD x = random_matrix(rng, rows, 2);
    using In = std::span<const VarD>;
    check_gradients("gaussian log_prob", {m1, s1, x}, [](TapeD&, In v) { return DiagGaussianD{v[0], v[1]}.log_prob(v[2]); });
    check_gradients("gaussian entropy", {m1, s1}, [](TapeD&, In v) { return DiagGaussianD{v[0], v[1]}.entropy(); });
    check_gradients("gaussian kl", {m1, s1, m2, s2},
                    [](TapeD&, In v) { return kl(DiagGaussianD{v[0], v[1]}, DiagGaussianD{v[2], v[3]}); });
    check_gradients("decoupled kl mean", {m1, s1, m2, s2},
                    [](TapeD&, In v) { return decoupled_kl_mean(DiagGaussianD{v[0], v[1]}, DiagGaussianD{v[2], v[3]}); });
    check_gradients("decoupled kl cov", {m1, s1, m2, s2},
                    [](TapeD&, In v) { return decoupled_kl_cov(DiagGaussianD{v[0], v[1]}, DiagGaussianD{v[2], v[3]}); });
    const MatrixD l1 = random_matrix(rng, rows, 4, -2, 2), l2 = random_matrix(rng, rows, 4, -2, 2);
    std::vector<int> idx(static_cast<std::size_t>(rows), 3);
    check_gradients("categorical log_prob", {l1}, [&](TapeD&, In v) { return CategoricalD(v[0]).log_prob(idx); });
    check_gradients("categorical entropy", {l1}, [](TapeD&, In v) { return CategoricalD(v[0]).entropy(); });
    check_gradients("categorical kl", {l1, l2}, [](TapeD&, In v) { return kl(CategoricalD(v[0]), CategoricalD(v[1])); });
    const MatrixD bits = (random_matrix(rng, rows, 4).array() > 0).cast<double>();
    check_gradients("bernoulli log_prob", {l1}, [&](TapeD& t, In v) { return BernoulliD{v[0]}.log_prob(t.constant(bits)); });
    check_gradients("bernoulli entropy", {l1}, [](TapeD&, In v) { return BernoulliD{v[0]}.entropy(); });
    check_gradients("bernoulli kl", {l1, l2}, [](TapeD&, In v) { return kl(BernoulliD{v[0]}, BernoulliD{v[1]}); });
  }
}

}  // namespace
}  // namespace ho2
