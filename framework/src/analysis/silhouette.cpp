#include "ho2/analysis/silhouette.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

namespace ho2 {

std::optional<double> silhouette_score(const PointMatrix& points, std::span<const int> labels) {
  const auto n = static_cast<std::size_t>(points.rows());
  if (labels.size() != n) throw std::invalid_argument("silhouette_score: one label per point is needed");
  // Dense cluster indices 0..K-1 and their sizes.
  std::map<int, std::size_t> dense;
  for (int l : labels) dense.emplace(l, 0);
  if (dense.size() < 2) return std::nullopt;
  std::size_t next = 0;
  for (auto& [label, index] : dense) index = next++;
  const std::size_t k = dense.size();
  std::vector<std::size_t> cluster(n), size(k, 0);
  for (std::size_t i = 0; i < n; ++i) ++size[cluster[i] = dense[labels[i]]];

  double total = 0;
  std::vector<double> sum(k);
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) sum[cluster[j]] += (points.row(static_cast<Eigen::Index>(i)) - points.row(static_cast<Eigen::Index>(j))).norm();
    const std::size_t own = cluster[i];
    if (size[own] < 2) continue;  // alone in its cluster: s(i) = 0
    const double a = sum[own] / static_cast<double>(size[own] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < k; ++c)
      if (c != own) b = std::min(b, sum[c] / static_cast<double>(size[c]));
    const double scale = std::max(a, b);
    if (scale > 0) total += (b - a) / scale;
  }
  return total / static_cast<double>(n);
}

}  // namespace ho2
