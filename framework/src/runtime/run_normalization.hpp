#pragma once
// A run's side of observation normalisation (runner.normalize_observations): the
// statistics its actors record, the moments the learner normalised its latest batch
// with (so the ones the online policy was trained with), and their checkpoint and
// transfer. Off, every scaling is the identity and nothing is recorded.
#include <memory>

#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/observation_normalizer.hpp"
#include "ho2/runtime/transfer.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class RunNormalization {
 public:
  RunNormalization(const Settings& runner, int observation_size);

  // What the actors record into; nullptr when off.
  ObservationStatistics* statistics() { return statistics_.get(); }
  // The learner: normalises a batch's observations with the statistics as of now.
  void normalize_batch(Matrix& observations);
  // The scaling of the learner's latest batch: publish it with the policy.
  const ObservationScaling& policy_scaling() const { return policy_scaling_; }

  void save(CheckpointState& state) const;
  // Throws CheckpointError when the checkpoint's statistics do not fit.
  void restore(const CheckpointState& state);
  // A fresh run that transfers parameters starts from the source policy's moments,
  // which its transferred parts were trained with; a source trained with the other
  // setting of normalize_observations is a TransferError.
  void adopt(const TransferResult& transfer);

 private:
  std::unique_ptr<ObservationStatistics> statistics_;
  int size_;
  float clip_;
  // Set together (set_policy_moments): the scaling is derived once per learner step.
  ObservationMoments policy_moments_;
  ObservationScaling policy_scaling_;

  void set_policy_moments(ObservationMoments moments);
};

// The scaling stored with a checkpoint's policy (identity when it has none);
// `runner` gives the clip.
ObservationScaling checkpoint_policy_scaling(const CheckpointState& state, const Settings& runner, int observation_size);

}  // namespace ho2
