#pragma once
// Trust-region terms of the M-step (HO2 paper, C.2, Eq. 16) from the framework's
// distributions: T_L split into a mean part and a covariance part (the decoupled
// Gaussian KL), T_H on the categorical option posterior and T_T on the termination
// Bernoullis. Every KL is KL(pi_target || pi_online), old policy first, the direction
// of the MPO papers and of ho2/ad/distributions.hpp. Each function returns an R x 1
// column of per-row KLs, averaged over the K options where the paper averages
// (1/M sum_j), so that padding rows can be masked by masked_mean().
#include "ho2/ad/distributions.hpp"

namespace ho2::mpo {

// Mean part of T_L: both Gaussians carry the target's stddev. mean/stddev are
// R x (K*A); the K diagonal Gaussians of a row are one K*A-dimensional diagonal
// Gaussian, whose KL is the sum of theirs, hence the factor 1/K.
template <class T>
BasicVar<T> gaussian_mean_kl(BasicVar<T> mean_online, BasicVar<T> mean_target, BasicVar<T> std_target,
                             int num_options) {
  const BasicDiagGaussian<T> target{mean_target, std_target};
  const BasicDiagGaussian<T> online{mean_online, std_target};
  return decoupled_kl_mean(target, online) * (T(1) / static_cast<T>(num_options));
}

// Covariance part of T_L: both Gaussians carry the target's mean.
template <class T>
BasicVar<T> gaussian_cov_kl(BasicVar<T> mean_target, BasicVar<T> std_online, BasicVar<T> std_target,
                            int num_options) {
  const BasicDiagGaussian<T> target{mean_target, std_target};
  const BasicDiagGaussian<T> online{mean_target, std_online};
  return decoupled_kl_cov(target, online) * (T(1) / static_cast<T>(num_options));
}

// T_H: KL between categoricals given by (log-)probabilities or logits, R x K.
template <class T>
BasicVar<T> categorical_kl(BasicVar<T> logits_online, BasicVar<T> logits_target) {
  return kl(BasicCategorical<T>(logits_target), BasicCategorical<T>(logits_online));
}

// T_T: KL between the termination Bernoullis of every option (logits R x K),
// averaged over the options.
template <class T>
BasicVar<T> bernoulli_kl(BasicVar<T> logits_online, BasicVar<T> logits_target) {
  return mean(kl(BasicBernoulli<T>{logits_target}, BasicBernoulli<T>{logits_online}), Axis::Cols);
}

// sum_r x_r * w_r for an R x 1 column x and constant weights w (the valid mask
// divided by the number of valid rows): the mean over real steps.
template <class T>
BasicVar<T> masked_mean(BasicVar<T> column, BasicVar<T> row_weights) {
  return sum(column * row_weights);
}

}  // namespace ho2::mpo
