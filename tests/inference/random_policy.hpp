#pragma once
// A random float policy output over a time-major segment, recorded as tape
// constants, with the double-precision brute-force reference of its posterior.
#include <cmath>
#include <optional>

#include "brute_force.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/rng.hpp"

namespace ho2::test {

struct RandomPolicySegment {
  int steps = 0, batch = 0, k = 0, a = 0;
  Matrix mean, stddev, controller, termination, actions;  // termination empty: mixture
  std::vector<int> executed;                              // T*B random options

  PolicyOutput output(Tape& tape) const {
    PolicyOutput p;
    p.num_options = k;
    p.action_size = a;
    p.mean = tape.constant(mean);
    p.stddev = tape.constant(stddev);
    if (k > 1) p.controller_logits = tape.constant(controller);
    if (termination.size() > 0) p.termination_logits = tape.constant(termination);
    return p;
  }

  // Exact posterior in double; conditioning multiplies in the Gaussian likelihoods.
  SegmentProbs probs(bool conditioning) const {
    const MatrixD c = controller.cast<double>(), x = termination.cast<double>();
    MatrixD loglik(steps * batch, k);
    for (int r = 0; r < steps * batch; ++r)
      for (int o = 0; o < k; ++o) {
        double l = 0;
        for (int d = 0; d < a; ++d) {
          const double z = (double(actions(r, d)) - mean(r, o * a + d)) / stddev(r, o * a + d);
          l += -0.5 * z * z - std::log(double(stddev(r, o * a + d))) - 0.5 * std::log(2 * 3.14159265358979323846);
        }
        loglik(r, o) = l;
      }
    return probs_from_logs(steps, batch, c, termination.size() > 0 ? &x : nullptr, conditioning ? &loglik : nullptr);
  }
};

inline Matrix uniform_matrix(Rng& rng, int rows, int cols, float lo, float hi) {
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = lo + (hi - lo) * static_cast<float>(rng.uniform());
  return m;
}

inline RandomPolicySegment random_policy_segment(std::uint64_t seed, int steps, int batch, int k, int a,
                                                 bool terminations) {
  Rng rng(seed);
  RandomPolicySegment s;
  s.steps = steps;
  s.batch = batch;
  s.k = k;
  s.a = a;
  const int rows = steps * batch;
  s.mean = uniform_matrix(rng, rows, k * a, -1, 1);
  s.stddev = uniform_matrix(rng, rows, k * a, 0.3f, 1.0f);
  s.controller = uniform_matrix(rng, rows, k, -2, 2);
  if (terminations) s.termination = uniform_matrix(rng, rows, k, -3, 3);
  s.actions = uniform_matrix(rng, rows, a, -1, 1);
  for (int r = 0; r < rows; ++r) s.executed.push_back(static_cast<int>(rng.next() % static_cast<std::uint64_t>(k)));
  return s;
}

}  // namespace ho2::test
