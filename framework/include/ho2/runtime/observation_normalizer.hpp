#pragma once
// Running observation normalisation (runner.normalize_observations; off by default).
//
// Each observation dimension is shifted by its mean and divided by its standard
// deviation over every observation the actors have recorded so far, then clipped to
// +-clip, as tonic's MeanStd normaliser does. The replay keeps raw observations: the
// learner normalises each batch with the statistics current at its step, and the
// actors and the evaluation act with the scaling published beside the parameters they
// run, so a policy sees observations scaled as it was trained on them.
// docs/experiments.md ("Observation normalisation") says when it helps.
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ho2/ad/tape.hpp"

namespace ho2 {

// A frozen normalisation x -> clamp((x - mean) * inverse_std, -clip, clip). The
// default is the identity (no statistics yet, or normalisation off).
struct ObservationScaling {
  std::vector<float> mean;
  std::vector<float> inverse_std;
  float clip = 0;

  bool identity() const { return mean.empty(); }
  // One observation, in place (its size must be the statistics').
  void apply(std::span<float> observation) const;
  // Every row of a matrix of observations, in place: its first mean.size() columns
  // (a network input row: the image columns after them are left as they are).
  void apply_rows(Matrix& observations) const;
};

// Per-dimension running mean and variance of observations, merged one batch of rows
// at a time (Chan, Golub and LeVeque's pairwise update, in double). A value: the
// runtime keeps the statistics its published policy was trained with beside the
// current ones.
struct ObservationMoments {
  // Standard deviations below this floor count as the floor, so a dimension that has
  // barely varied yet is not blown up by a near-zero divisor.
  static constexpr double kMinStd = 1e-2;

  double count = 0;
  std::vector<double> mean, m2;  // m2: sum of squared deviations from the mean

  explicit ObservationMoments(int size = 0);
  int size() const { return static_cast<int>(mean.size()); }
  // `rows` holds whole observations, one after the other.
  void add(std::span<const float> rows);
  // As if `other`'s observations had been added (same size).
  void merge(const ObservationMoments& other);
  // The normalisation these moments give (the identity before any observation).
  ObservationScaling scaling(float clip) const;

  // Checkpoint state, and back: `load` throws SerializationError on a blob of
  // another size, or with a negative or non-finite entry.
  std::string save() const;
  static ObservationMoments load(std::string_view blob, int size);
};

// The moments the actors add to while the learner reads them.
class ObservationStatistics {
 public:
  explicit ObservationStatistics(int size) : size_(size), moments_(size) {}
  void record(std::span<const float> rows);
  ObservationMoments moments() const;
  void restore(ObservationMoments moments);

 private:
  int size_;
  mutable std::mutex mutex_;
  ObservationMoments moments_;
};

}  // namespace ho2
