#include "ho2/analysis/points.hpp"

#include <algorithm>
#include <numeric>

namespace ho2 {

Eigen::MatrixXd squared_distances(const PointMatrix& points) {
  const Eigen::Index n = points.rows();
  Eigen::MatrixXd d(n, n);
  // Differences rather than |x|^2 + |y|^2 - 2xy: no cancellation for close points.
  for (Eigen::Index i = 0; i < n; ++i) {
    d(i, i) = 0;
    for (Eigen::Index j = i + 1; j < n; ++j) d(i, j) = d(j, i) = (points.row(i) - points.row(j)).squaredNorm();
  }
  return d;
}

std::vector<std::size_t> subsample(std::size_t n, std::size_t cap, Rng& rng) {
  std::vector<std::size_t> index(n);
  std::iota(index.begin(), index.end(), std::size_t{0});
  if (n <= cap) return index;
  // Partial Fisher-Yates: the first `cap` entries become a uniform sample.
  for (std::size_t i = 0; i < cap; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng.uniform() * static_cast<double>(n - i));
    std::swap(index[i], index[std::min(j, n - 1)]);
  }
  index.resize(cap);
  std::sort(index.begin(), index.end());
  return index;
}

}  // namespace ho2
