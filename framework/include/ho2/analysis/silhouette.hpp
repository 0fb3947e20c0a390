#pragma once
// The silhouette score (Rousseeuw 1987) of option labels in a space: the HO2
// paper's "cluster score" (appendix A.1, Table 2), a value in [-1, 1], higher when the steps of one
// option lie together and apart from the other options' steps.
#include <optional>
#include <span>

#include "ho2/analysis/points.hpp"

namespace ho2 {

// For each point i with label c: a(i) = mean Euclidean distance to the other points
// labelled c, b(i) = the smallest mean distance to the points of another label,
// s(i) = (b - a) / max(a, b). The score is the mean of s(i) over all points.
// Degenerate cases, as scikit-learn handles them:
// - a point alone in its label has s(i) = 0;
// - a(i) = b(i) = 0 (coincident points of different labels) gives s(i) = 0;
// - fewer than two distinct labels: no "other" cluster exists, the score is
//   undefined and the result is empty (reported as null / "n/a").
// Cost O(N^2 D) time, O(N K) memory: no N x N matrix is held.
std::optional<double> silhouette_score(const PointMatrix& points, std::span<const int> labels);

}  // namespace ho2
