#pragma once
// Reference posteriors by enumerating every option sequence of a segment, straight
// from the generative model (docs/algorithm.md, "The option policy"): o_0 ~ pi_C,
// o_t ~ pi_H(. | s_t, o_{t-1}), a_t ~ pi_L(. | s_t, o_t). All probabilities in
// plain (not log) space, double precision. Rows are time-major (r = t * B + b).
#include <cmath>
#include <functional>
#include <vector>

#include "ho2/ad/tape.hpp"

namespace ho2::test {

struct SegmentProbs {
  int steps = 0, batch = 0, k = 0;
  MatrixD controller;   // T*B x K: pi_C(o | s_t)
  MatrixD termination;  // T*B x K: beta(s_t, o); empty: beta == 1 (mixture)
  MatrixD likelihood;   // T*B x K: pi_L(a_t | s_t, o); empty: no action conditioning
  double beta(int r, int o) const { return termination.size() == 0 ? 1.0 : termination(r, o); }
  double lik(int r, int o) const { return likelihood.size() == 0 ? 1.0 : likelihood(r, o); }
};

inline double softmax_entry(const MatrixD& logits, int r, int o) {
  double s = 0;
  for (int j = 0; j < logits.cols(); ++j) s += std::exp(logits(r, j));
  return std::exp(logits(r, o)) / s;
}

// Probabilities from logits (softmax / sigmoid) and log-likelihoods (exp).
inline SegmentProbs probs_from_logs(int steps, int batch, const MatrixD& controller_logits,
                                    const MatrixD* termination_logits, const MatrixD* log_likelihood) {
  SegmentProbs p;
  p.steps = steps;
  p.batch = batch;
  p.k = static_cast<int>(controller_logits.cols());
  p.controller.resize(controller_logits.rows(), p.k);
  for (int r = 0; r < controller_logits.rows(); ++r)
    for (int o = 0; o < p.k; ++o) p.controller(r, o) = softmax_entry(controller_logits, r, o);
  if (termination_logits) p.termination = (1.0 + (-termination_logits->array()).exp()).inverse().matrix();
  if (log_likelihood) p.likelihood = log_likelihood->array().exp().matrix();
  return p;
}

// alpha_t(o) = p(o_t = o | h_t) by enumerating all K^(t+1) sequences (o_0..o_t).
inline MatrixD brute_force_posterior(const SegmentProbs& p) {
  MatrixD alpha = MatrixD::Zero(p.steps * p.batch, p.k);
  for (int b = 0; b < p.batch; ++b)
    for (int t = 0; t < p.steps; ++t) {
      std::vector<int> seq(static_cast<std::size_t>(t + 1), 0);
      double total = 0;
      std::vector<double> mass(static_cast<std::size_t>(p.k), 0.0);
      for (;;) {
        double w = p.controller(b, seq[0]);
        for (int tau = 1; tau <= t; ++tau) {
          const int r = tau * p.batch + b, prev = seq[tau - 1], cur = seq[tau];
          const double h = (prev == cur ? 1.0 - p.beta(r, prev) : 0.0) + p.beta(r, prev) * p.controller(r, cur);
          w *= h * p.lik((tau - 1) * p.batch + b, prev);
        }
        mass[seq[t]] += w;
        total += w;
        int i = 0;
        while (i <= t && ++seq[i] == p.k) seq[i++] = 0;
        if (i > t) break;
      }
      for (int o = 0; o < p.k; ++o) alpha(t * p.batch + b, o) = mass[o] / total;
    }
  return alpha;
}

// The same posterior with at most `max_switches` terminations (HO2 paper, Eq. 17): every
// step tau >= 1 is an event, "stay" (1 - beta(o_{tau-1})) or "terminate and draw o"
// (beta(o_{tau-1}) pi_C(o)), so the (K+1)^t event sequences with their switch counts
// are enumerated and those over the limit dropped.
inline MatrixD brute_force_limited_posterior(const SegmentProbs& p, int max_switches) {
  MatrixD alpha = MatrixD::Zero(p.steps * p.batch, p.k);
  for (int b = 0; b < p.batch; ++b)
    for (int t = 0; t < p.steps; ++t) {
      std::vector<double> mass(static_cast<std::size_t>(p.k), 0.0);
      double total = 0;
      for (int o0 = 0; o0 < p.k; ++o0) {
        std::vector<int> events(static_cast<std::size_t>(t), 0);  // 0: stay, 1 + o: switch to o
        for (;;) {
          int cur = o0, switches = 0;
          double w = p.controller(b, o0);
          for (int tau = 1; tau <= t; ++tau) {
            const int r = tau * p.batch + b;
            w *= p.lik((tau - 1) * p.batch + b, cur);
            const int e = events[static_cast<std::size_t>(tau - 1)];
            if (e == 0) {
              w *= 1.0 - p.beta(r, cur);
            } else {
              w *= p.beta(r, cur) * p.controller(r, e - 1);
              cur = e - 1;
              ++switches;
            }
          }
          if (switches <= max_switches) {
            mass[cur] += w;
            total += w;
          }
          int i = 0;
          while (i < t && ++events[i] == p.k + 1) events[i++] = 0;
          if (i >= t) break;
        }
      }
      for (int o = 0; o < p.k; ++o) alpha(t * p.batch + b, o) = mass[o] / total;
    }
  return alpha;
}

}  // namespace ho2::test
