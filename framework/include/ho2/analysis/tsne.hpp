#pragma once
// Exact t-SNE (van der Maaten and Hinton 2008): the 2-D projection of the action,
// state and task spaces in the HO2 paper's Figure 10. Exact (O(N^2) per iteration) is
// fast enough at the few thousand points an analysis plots, and needs no tree.
#include <cstdint>

#include "ho2/analysis/points.hpp"

namespace ho2 {

struct TsneSettings {
  double perplexity = 30;  // effective neighbour count; clamped to [1, (N - 1) / 3]
  int iterations = 1000;
  int exaggeration_iterations = 250;  // P is multiplied by `exaggeration` in these
  double exaggeration = 12;
  double learning_rate = 0;  // 0: max(N / exaggeration / 4, 50) (scikit-learn's "auto")
  std::uint64_t seed = 0;    // of the initial layout: equal seeds give equal output
};

// The N x 2 embedding of the rows of `points`. Per point, the Gaussian bandwidth is
// found by bisection so the conditional distribution has the requested perplexity;
// the symmetrised P is matched by a Student-t Q with gradient descent, momentum 0.5
// then 0.8 (after the exaggeration phase) and per-coordinate adaptive gains. Single
// threaded and in a fixed order, so a seed gives bit-identical output.
PointMatrix tsne(const PointMatrix& points, const TsneSettings& settings);

}  // namespace ho2
