#include "ho2/analysis/tsne.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ho2 {

namespace {

// Row i of the conditional P_{j|i} with the bandwidth that gives entropy log(perplexity).
// Distances are shifted by the row's smallest so exp() never underflows to all zeros;
// the shift cancels in the normalisation.
void conditional_row(const Eigen::MatrixXd& d, Eigen::Index i, double perplexity, Eigen::MatrixXd& p) {
  const Eigen::Index n = d.rows();
  double dmin = std::numeric_limits<double>::infinity(), dmean = 0;
  for (Eigen::Index j = 0; j < n; ++j)
    if (j != i) {
      dmin = std::min(dmin, d(i, j));
      dmean += d(i, j);
    }
  dmean /= static_cast<double>(n - 1);
  const double target = std::log(perplexity);
  double beta = dmean - dmin > 0 ? 1.0 / (dmean - dmin) : 1.0;  // precision 1 / (2 sigma^2)
  double lo = 0, hi = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 100; ++attempt) {
    double sum = 0, weighted = 0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double v = j == i ? 0.0 : std::exp(-(d(i, j) - dmin) * beta);
      p(i, j) = v;
      sum += v;
      weighted += v * (d(i, j) - dmin);
    }
    const double entropy = std::log(sum) + beta * weighted / sum;
    p.row(i) /= sum;
    if (std::abs(entropy - target) < 1e-5) break;
    if (entropy > target) {  // too flat: narrow the kernel
      lo = beta;
      beta = std::isinf(hi) ? beta * 2 : (beta + hi) / 2;
    } else {
      hi = beta;
      beta = (beta + lo) / 2;
    }
  }
}

}  // namespace

PointMatrix tsne(const PointMatrix& points, const TsneSettings& s) {
  const Eigen::Index n = points.rows();
  PointMatrix y = PointMatrix::Zero(n, 2);
  if (n < 2) return y;
  const double perplexity = std::max(1.0, std::min(s.perplexity, static_cast<double>(n - 1) / 3.0));
  const Eigen::MatrixXd d = squared_distances(points);
  Eigen::MatrixXd p(n, n);
  for (Eigen::Index i = 0; i < n; ++i) conditional_row(d, i, perplexity, p);
  // Symmetrised joint distribution, floored so log and ratios stay finite.
  Eigen::MatrixXd joint = ((p + p.transpose()) / (2.0 * static_cast<double>(n))).cwiseMax(1e-12);
  joint.diagonal().setZero();

  Rng rng(s.seed);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c) y(i, c) = 1e-4 * rng.normal();
  const double rate = s.learning_rate > 0 ? s.learning_rate : std::max(static_cast<double>(n) / s.exaggeration / 4, 50.0);
  PointMatrix update = PointMatrix::Zero(n, 2), gains = PointMatrix::Ones(n, 2), grad(n, 2);
  Eigen::MatrixXd kernel(n, n);  // Student-t numerators 1 / (1 + |y_i - y_j|^2)
  for (int it = 0; it < s.iterations; ++it) {
    const bool early = it < s.exaggeration_iterations;
    const double exaggeration = early ? s.exaggeration : 1.0, momentum = early ? 0.5 : 0.8;
    double kernel_sum = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      kernel(i, i) = 0;
      for (Eigen::Index j = i + 1; j < n; ++j) {
        const double dx = y(i, 0) - y(j, 0), dy = y(i, 1) - y(j, 1);
        kernel(i, j) = kernel(j, i) = 1.0 / (1.0 + dx * dx + dy * dy);
        kernel_sum += 2 * kernel(i, j);
      }
    }
    // dC/dy_i = 4 sum_j (p_ij - q_ij) k_ij (y_i - y_j).
    grad.setZero();
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = i + 1; j < n; ++j) {
        const double q = std::max(kernel(i, j) / kernel_sum, 1e-12);
        const double w = 4 * (exaggeration * joint(i, j) - q) * kernel(i, j);
        const double gx = w * (y(i, 0) - y(j, 0)), gy = w * (y(i, 1) - y(j, 1));
        grad(i, 0) += gx;
        grad(i, 1) += gy;
        grad(j, 0) -= gx;
        grad(j, 1) -= gy;
      }
    // Gains grow where the gradient keeps flipping the step's direction (Jacobs 1988).
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 2; ++c) {
        const bool flipped = (grad(i, c) > 0) != (update(i, c) > 0);
        gains(i, c) = std::max(flipped ? gains(i, c) + 0.2 : gains(i, c) * 0.8, 0.01);
        update(i, c) = momentum * update(i, c) - rate * gains(i, c) * grad(i, c);
        y(i, c) += update(i, c);
      }
    y.rowwise() -= y.colwise().mean();
  }
  return y;
}

}  // namespace ho2
