// Exact t-SNE keeps well-separated clusters apart, and is deterministic.
#include <doctest/doctest.h>

#include <limits>
#include <vector>

#include "ho2/analysis/silhouette.hpp"
#include "ho2/analysis/tsne.hpp"

using namespace ho2;

namespace {

// Fraction of points whose nearest other point (in the embedding) has their label.
double nearest_neighbour_purity(const PointMatrix& y, const std::vector<int>& labels) {
  int same = 0;
  for (Eigen::Index i = 0; i < y.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Index nearest = 0;
    for (Eigen::Index j = 0; j < y.rows(); ++j)
      if (j != i && (y.row(i) - y.row(j)).squaredNorm() < best) {
        best = (y.row(i) - y.row(j)).squaredNorm();
        nearest = j;
      }
    same += labels[static_cast<std::size_t>(i)] == labels[static_cast<std::size_t>(nearest)] ? 1 : 0;
  }
  return static_cast<double>(same) / static_cast<double>(y.rows());
}

}  // namespace

TEST_CASE("t-SNE keeps separated 10-D clusters separated in 2-D") {
  Rng rng(3);
  const int clusters = 4, per = 40, dims = 10;
  PointMatrix x(clusters * per, dims);
  std::vector<int> labels;
  for (int c = 0; c < clusters; ++c)
    for (int i = 0; i < per; ++i) {
      labels.push_back(c);
      for (int d = 0; d < dims; ++d) x(c * per + i, d) = (d == c ? 15.0 : 0.0) + rng.normal();
    }
  TsneSettings settings;
  settings.perplexity = 20;
  settings.seed = 11;
  const PointMatrix y = tsne(x, settings);
  REQUIRE(y.rows() == x.rows());
  REQUIRE(y.cols() == 2);
  CHECK(y.allFinite());
  CHECK(nearest_neighbour_purity(y, labels) > 0.95);
  CHECK(*silhouette_score(y, labels) > 0.5);
  // Same seed, same layout.
  CHECK(tsne(x, settings) == y);
}

TEST_CASE("t-SNE on tiny and degenerate inputs") {
  CHECK(tsne(PointMatrix::Zero(0, 3), {}).rows() == 0);
  CHECK(tsne(PointMatrix::Ones(1, 3), {}) == PointMatrix::Zero(1, 2));
  // Perplexity clamps to what 5 points allow; identical points stay finite.
  TsneSettings s;
  s.iterations = 100;
  CHECK(tsne(PointMatrix::Ones(5, 3), s).allFinite());
  PointMatrix few(5, 1);
  few << 0, 1, 2, 10, 11;
  CHECK(tsne(few, s).allFinite());
}
