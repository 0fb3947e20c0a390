#pragma once
// Distributions over tape Vars, batched by rows (one distribution per row).
// Log-probs, entropies and KLs are differentiable Vars; sample() draws plain values
// with ho2::Rng, rsample() draws reparameterised (differentiable) Gaussian samples.
//
// Shapes: DiagGaussian and Categorical give one value per row (N x 1; the Gaussian
// sums over its D dimensions). Bernoulli is elementwise: an N x K logits Var is N*K
// independent Bernoullis and every result is N x K.
//
// KL direction (Abdolmaleki et al. 2018, MPO and "Relative Entropy Regularized Policy
// Iteration", Sec. 4.2.1): the trust region is KL(pi_old || pi_new), old (target)
// first. The decoupled Gaussian parts are
//   KL_mean = KL(N(mu_old, S_old) || N(mu_new, S_old)) = 1/2 (mu_new - mu_old)^T S_old^-1 (mu_new - mu_old)
//   KL_cov  = KL(N(mu_old, S_old) || N(mu_old, S_new)) = 1/2 (tr(S_new^-1 S_old) - D + ln|S_new| / |S_old|)
// KL_mean is symmetric, so it also equals KL(N(mu_new, S_old) || N(mu_old, S_old)).
// KL_cov is not: the reversed form KL(N(mu_old, S_new) || N(mu_old, S_old)) is a
// different function; use kl() with the arguments swapped if that is wanted.
#include "ho2/ad/ops.hpp"
#include "ho2/rng.hpp"

#include <span>
#include <vector>

namespace ho2 {

// Diagonal Gaussian per row: mean and stddev are N x D (stddev > 0).
template <class T>
struct BasicDiagGaussian {
  BasicVar<T> mean;
  BasicVar<T> stddev;

  // log density of each row of x (N x D), N x 1.
  BasicVar<T> log_prob(BasicVar<T> x) const;
  // Differential entropy per row, N x 1.
  BasicVar<T> entropy() const;
  // N x D draw, no gradient.
  MatrixT<T> sample(Rng& rng) const;
  // mean + stddev * eps with eps ~ N(0, I): gradients reach mean and stddev.
  BasicVar<T> rsample(Rng& rng) const;
};

// Categorical per row from N x K logits (log_probs = log_softmax(logits) over columns).
template <class T>
struct BasicCategorical {
  // Normalises the logits.
  explicit BasicCategorical(BasicVar<T> logits);

  BasicVar<T> logits;
  BasicVar<T> log_probs;

  // N x K probabilities.
  BasicVar<T> probs() const;
  // log p(index[r]) for each row r, N x 1 (index.size() == N).
  BasicVar<T> log_prob(std::span<const int> index) const;
  // Entropy per row, N x 1.
  BasicVar<T> entropy() const;
  // One category per row, no gradient.
  std::vector<int> sample(Rng& rng) const;
};

// Independent Bernoullis from N x K logits (p = sigmoid(logits)).
template <class T>
struct BasicBernoulli {
  BasicVar<T> logits;

  // N x K probabilities of 1.
  BasicVar<T> probs() const;
  // Elementwise log p(x) for x in {0, 1} (N x K).
  BasicVar<T> log_prob(BasicVar<T> x) const;
  // Elementwise entropy, N x K.
  BasicVar<T> entropy() const;
  // N x K draw of 0 / 1 values, no gradient.
  MatrixT<T> sample(Rng& rng) const;
};

// KL(p || q) per row, N x 1.
template <class T> BasicVar<T> kl(const BasicDiagGaussian<T>& p, const BasicDiagGaussian<T>& q);
// KL(p || q) per row, N x 1.
template <class T> BasicVar<T> kl(const BasicCategorical<T>& p, const BasicCategorical<T>& q);
// Elementwise KL(p || q), N x K.
template <class T> BasicVar<T> kl(const BasicBernoulli<T>& p, const BasicBernoulli<T>& q);
// MPO decoupled mean part KL(N(mu_old, S_old) || N(mu_new, S_old)) per row (see top).
template <class T> BasicVar<T> decoupled_kl_mean(const BasicDiagGaussian<T>& old_dist, const BasicDiagGaussian<T>& new_dist);
// MPO decoupled covariance part KL(N(mu_old, S_old) || N(mu_old, S_new)) per row.
template <class T> BasicVar<T> decoupled_kl_cov(const BasicDiagGaussian<T>& old_dist, const BasicDiagGaussian<T>& new_dist);

using DiagGaussian = BasicDiagGaussian<float>;
using DiagGaussianD = BasicDiagGaussian<double>;
using Categorical = BasicCategorical<float>;
using CategoricalD = BasicCategorical<double>;
using Bernoulli = BasicBernoulli<float>;
using BernoulliD = BasicBernoulli<double>;

extern template struct BasicDiagGaussian<float>;
extern template struct BasicDiagGaussian<double>;
extern template struct BasicCategorical<float>;
extern template struct BasicCategorical<double>;
extern template struct BasicBernoulli<float>;
extern template struct BasicBernoulli<double>;

}  // namespace ho2
