#pragma once
// Point sets of the option analysis: one row per recorded step, one column per
// dimension of the space (actions, state groups, task groups), in double so
// distances of nearby points keep their digits.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "ho2/rng.hpp"

namespace ho2 {

using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// N x N matrix of squared Euclidean distances between the rows of `points`
// (exactly 0 on the diagonal, symmetric).
Eigen::MatrixXd squared_distances(const PointMatrix& points);

// `cap` distinct indices of [0, n) drawn uniformly (all of them when n <= cap),
// in increasing order; deterministic given the generator.
std::vector<std::size_t> subsample(std::size_t n, std::size_t cap, Rng& rng);

}  // namespace ho2
