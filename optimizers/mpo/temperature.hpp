#pragma once
// The E-step's non-parametric improvement (HO2 paper, C.1): the temperature dual of
// Eq. 15 on sampled Q values and the weights q_tj = softmax_j(Q_tj / eta) it yields.
//
// With N samples per state drawn from the (target) policy, the expectation inside
// Eq. 15 becomes a mean over samples, so
//   g(eta) = eta * epsilon + eta * mean_t [ logsumexp_j(Q_tj / eta) - log N ],
// and dg/deta = epsilon + mean_t [logsumexp_j(Q_tj / eta) - log N]
//               - mean_t sum_j q_tj Q_tj / eta   (q_tj the softmax weights).
// Both are evaluated in closed form here: the dual is a function of one scalar per
// task, so a tape would only add overhead.
#include <cmath>
#include <span>

#include "ho2/ad/tape.hpp"

namespace ho2::mpo {

struct DualEvaluation {
  double value = 0;       // g(eta)
  double derivative = 0;  // dg / deta
};

// g and dg/deta over the rows r of `q` (R x N samples) with row_weight[r] > 0; the
// weights must sum to one over the rows that belong to this dual (for a mean over
// valid steps: valid / number of valid rows).
template <class T>
DualEvaluation temperature_dual(const MatrixT<T>& q, std::span<const float> row_weight, double eta, double epsilon) {
  const double log_n = std::log(static_cast<double>(q.cols()));
  double mean_lse = 0;
  double mean_weighted_q = 0;
  for (Eigen::Index r = 0; r < q.rows(); ++r) {
    const double w = row_weight[static_cast<std::size_t>(r)];
    if (w <= 0) continue;
    const double top = static_cast<double>(q.row(r).maxCoeff());
    double z = 0;
    double zq = 0;
    for (Eigen::Index j = 0; j < q.cols(); ++j) {
      const double qj = static_cast<double>(q(r, j));
      const double e = std::exp((qj - top) / eta);
      z += e;
      zq += e * qj;
    }
    mean_lse += w * (top / eta + std::log(z));
    mean_weighted_q += w * zq / z;
  }
  DualEvaluation out;
  out.value = eta * epsilon + eta * (mean_lse - log_n);
  out.derivative = epsilon + (mean_lse - log_n) - mean_weighted_q / eta;
  return out;
}

// The detached E-step weights: out(r, j) = softmax_j(q(r, j) / eta[r]) (one
// temperature per row: the temperature of the row's task).
template <class T>
void sample_weights(const MatrixT<T>& q, std::span<const double> eta, MatrixT<T>& out) {
  out.resize(q.rows(), q.cols());
  for (Eigen::Index r = 0; r < q.rows(); ++r) {
    const T inv_eta = static_cast<T>(1.0 / eta[static_cast<std::size_t>(r)]);
    const T top = q.row(r).maxCoeff();
    out.row(r) = ((q.row(r).array() - top) * inv_eta).exp();
    out.row(r) /= out.row(r).sum();
  }
}

}  // namespace ho2::mpo
