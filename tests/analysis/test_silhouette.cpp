// Silhouette score (the HO2 paper's cluster score, Table 2) against hand-computed values,
// and its limits on separated and overlapping point sets.
#include <doctest/doctest.h>

#include <vector>

#include "ho2/analysis/silhouette.hpp"

using namespace ho2;

namespace {

PointMatrix points(const std::vector<std::vector<double>>& rows) {
  PointMatrix m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows[0].size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  return m;
}

}  // namespace

TEST_CASE("silhouette of a small 1-D set equals the hand computation") {
  // x = 0, 1 (label 0) and 4, 6 (label 1):
  //   x=0: a = 1, b = (4 + 6) / 2 = 5,   s = 4 / 5     = 0.8
  //   x=1: a = 1, b = (3 + 5) / 2 = 4,   s = 3 / 4     = 0.75
  //   x=4: a = 2, b = (4 + 3) / 2 = 3.5, s = 1.5 / 3.5 = 0.428571...
  //   x=6: a = 2, b = (6 + 5) / 2 = 5.5, s = 3.5 / 5.5 = 0.636363...
  //   mean = (0.8 + 0.75 + 3/7 + 7/11) / 4 = 0.653733766...
  const double expected = (0.8 + 0.75 + 3.0 / 7.0 + 7.0 / 11.0) / 4.0;
  CHECK(*silhouette_score(points({{0}, {1}, {4}, {6}}), std::vector<int>{0, 0, 1, 1}) == doctest::Approx(expected).epsilon(1e-12));
}

TEST_CASE("silhouette in 2-D with Euclidean distances and a singleton") {
  // (0,0) and (3,4) label 0, (0,4) label 2 (alone: s = 0).
  //   (0,0): a = 5, b = |(0,0)-(0,4)| = 4, s = (4 - 5) / 5 = -0.2
  //   (3,4): a = 5, b = |(3,4)-(0,4)| = 3, s = (3 - 5) / 5 = -0.4
  //   mean = (-0.2 - 0.4 + 0) / 3 = -0.2
  CHECK(*silhouette_score(points({{0, 0}, {3, 4}, {0, 4}}), std::vector<int>{0, 0, 2}) == doctest::Approx(-0.2).epsilon(1e-12));
}

TEST_CASE("silhouette degenerate cases") {
  // One label: no other cluster, undefined.
  CHECK_FALSE(silhouette_score(points({{0}, {1}, {2}}), std::vector<int>{3, 3, 3}).has_value());
  // Coincident points of two labels: a = b = 0 gives s = 0.
  CHECK(*silhouette_score(points({{1, 1}, {1, 1}, {1, 1}, {1, 1}}), std::vector<int>{0, 0, 1, 1}) == 0.0);
}

TEST_CASE("silhouette is close to 1 for separated blobs and near 0 for overlapping ones") {
  Rng rng(7);
  const int n = 100;
  PointMatrix separated(2 * n, 3), overlapping(2 * n, 3);
  std::vector<int> labels;
  for (int i = 0; i < 2 * n; ++i) {
    const int label = i % 2;
    labels.push_back(label);
    for (int c = 0; c < 3; ++c) {
      separated(i, c) = 20.0 * label + rng.normal();
      overlapping(i, c) = rng.normal();
    }
  }
  const double s = *silhouette_score(separated, labels);
  CHECK(s > 0.9);
  CHECK(s <= 1.0);
  CHECK(std::abs(*silhouette_score(overlapping, labels)) < 0.05);
}
