// Distributions composed from tape ops: their gradients follow from the ops' checked
// backward rules.
#include "ho2/ad/distributions.hpp"

#include <cmath>
#include <numbers>

namespace ho2 {
namespace {

template <class T>
MatrixT<T> standard_normal(Rng& rng, Eigen::Index rows, Eigen::Index cols) {
  MatrixT<T> eps(rows, cols);
  for (Eigen::Index i = 0; i < eps.size(); ++i) eps.data()[i] = static_cast<T>(rng.normal());
  return eps;
}

}  // namespace

template <class T>
BasicVar<T> BasicDiagGaussian<T>::log_prob(BasicVar<T> x) const {
  const T half_log_2pi = T(0.5 * std::log(2.0 * std::numbers::pi));
  const BasicVar<T> z = (x - mean) / stddev;
  return sum(square(z) * T(-0.5) - log(stddev), Axis::Cols) - half_log_2pi * static_cast<T>(mean.cols());
}

template <class T>
BasicVar<T> BasicDiagGaussian<T>::entropy() const {
  const T half_log_2pi_e = T(0.5 * (std::log(2.0 * std::numbers::pi) + 1.0));
  return sum(log(stddev), Axis::Cols) + half_log_2pi_e * static_cast<T>(mean.cols());
}

template <class T>
MatrixT<T> BasicDiagGaussian<T>::sample(Rng& rng) const {
  const BasicTape<T>& tape = *mean.tape;
  return tape.value(mean) + (tape.value(stddev).array() * standard_normal<T>(rng, mean.rows(), mean.cols()).array()).matrix();
}

template <class T>
BasicVar<T> BasicDiagGaussian<T>::rsample(Rng& rng) const {
  return mean + stddev * mean.tape->constant(standard_normal<T>(rng, mean.rows(), mean.cols()));
}

template <class T>
BasicCategorical<T>::BasicCategorical(BasicVar<T> l) : logits(l), log_probs(log_softmax(l, Axis::Cols)) {}

template <class T>
BasicVar<T> BasicCategorical<T>::probs() const {
  return exp(log_probs);
}

template <class T>
BasicVar<T> BasicCategorical<T>::log_prob(std::span<const int> index) const {
  return gather_entries(log_probs, index);
}

template <class T>
BasicVar<T> BasicCategorical<T>::entropy() const {
  return -sum(probs() * log_probs, Axis::Cols);
}

template <class T>
std::vector<int> BasicCategorical<T>::sample(Rng& rng) const {
  const MatrixT<T>& lp = log_probs.tape->value(log_probs);
  std::vector<int> out(static_cast<std::size_t>(lp.rows()));
  std::vector<double> p(static_cast<std::size_t>(lp.cols()));
  for (Eigen::Index r = 0; r < lp.rows(); ++r) {
    for (Eigen::Index k = 0; k < lp.cols(); ++k) p[static_cast<std::size_t>(k)] = std::exp(static_cast<double>(lp(r, k)));
    out[static_cast<std::size_t>(r)] = rng.categorical(std::span<const double>(p));
  }
  return out;
}

template <class T>
BasicVar<T> BasicBernoulli<T>::probs() const {
  return sigmoid(logits);
}

template <class T>
BasicVar<T> BasicBernoulli<T>::log_prob(BasicVar<T> x) const {
  // x log p + (1 - x) log(1 - p), with log p = log_sigmoid(l), log(1 - p) = log_sigmoid(-l).
  return x * log_sigmoid(logits) + (T(1) - x) * log_sigmoid(-logits);
}

template <class T>
BasicVar<T> BasicBernoulli<T>::entropy() const {
  const BasicVar<T> p = probs();
  return -(p * log_sigmoid(logits) + (T(1) - p) * log_sigmoid(-logits));
}

template <class T>
MatrixT<T> BasicBernoulli<T>::sample(Rng& rng) const {
  const MatrixT<T>& l = logits.tape->value(logits);
  MatrixT<T> out(l.rows(), l.cols());
  for (Eigen::Index i = 0; i < l.size(); ++i) {
    const double p = 1.0 / (1.0 + std::exp(-static_cast<double>(l.data()[i])));
    out.data()[i] = rng.uniform() < p ? T(1) : T(0);
  }
  return out;
}

template <class T>
BasicVar<T> kl(const BasicDiagGaussian<T>& p, const BasicDiagGaussian<T>& q) {
  // sum_d log(sq / sp) + (sp^2 + (mp - mq)^2) / (2 sq^2) - 1/2
  const BasicVar<T> terms = log(q.stddev) - log(p.stddev) +
                            (square(p.stddev) + square(p.mean - q.mean)) / (T(2) * square(q.stddev)) - T(0.5);
  return sum(terms, Axis::Cols);
}

template <class T>
BasicVar<T> kl(const BasicCategorical<T>& p, const BasicCategorical<T>& q) {
  return sum(p.probs() * (p.log_probs - q.log_probs), Axis::Cols);
}

template <class T>
BasicVar<T> kl(const BasicBernoulli<T>& p, const BasicBernoulli<T>& q) {
  const BasicVar<T> pp = p.probs();
  return pp * (log_sigmoid(p.logits) - log_sigmoid(q.logits)) +
         (T(1) - pp) * (log_sigmoid(-p.logits) - log_sigmoid(-q.logits));
}

template <class T>
BasicVar<T> decoupled_kl_mean(const BasicDiagGaussian<T>& old_dist, const BasicDiagGaussian<T>& new_dist) {
  return kl(old_dist, BasicDiagGaussian<T>{new_dist.mean, old_dist.stddev});
}

template <class T>
BasicVar<T> decoupled_kl_cov(const BasicDiagGaussian<T>& old_dist, const BasicDiagGaussian<T>& new_dist) {
  return kl(old_dist, BasicDiagGaussian<T>{old_dist.mean, new_dist.stddev});
}

#define HO2_INSTANTIATE(T)                                                                            \
  template struct BasicDiagGaussian<T>;                                                               \
  template struct BasicCategorical<T>;                                                                \
  template struct BasicBernoulli<T>;                                                                  \
  template BasicVar<T> kl(const BasicDiagGaussian<T>&, const BasicDiagGaussian<T>&);                  \
  template BasicVar<T> kl(const BasicCategorical<T>&, const BasicCategorical<T>&);                    \
  template BasicVar<T> kl(const BasicBernoulli<T>&, const BasicBernoulli<T>&);                        \
  template BasicVar<T> decoupled_kl_mean(const BasicDiagGaussian<T>&, const BasicDiagGaussian<T>&);   \
  template BasicVar<T> decoupled_kl_cov(const BasicDiagGaussian<T>&, const BasicDiagGaussian<T>&);
HO2_INSTANTIATE(float)
HO2_INSTANTIATE(double)
#undef HO2_INSTANTIATE

}  // namespace ho2
