#include "run_normalization.hpp"

#include <utility>

#include "ho2/ad/serialization.hpp"
#include "ho2/errors.hpp"

namespace ho2 {
namespace {

ObservationMoments load_moments(const std::string& blob, int size, const char* what) {
  try {
    return ObservationMoments::load(blob, size);
  } catch (const SerializationError& e) {
    throw CheckpointError(std::string("the checkpoint's ") + what + " do not fit this experiment: " + e.what());
  }
}

}  // namespace

RunNormalization::RunNormalization(const Settings& runner, int observation_size)
    : size_(observation_size), clip_(static_cast<float>(runner.get_float("observation_clip"))) {
  if (runner.get_bool("normalize_observations")) statistics_ = std::make_unique<ObservationStatistics>(size_);
}

void RunNormalization::set_policy_moments(ObservationMoments moments) {
  policy_moments_ = std::move(moments);
  policy_scaling_ = policy_moments_.scaling(clip_);
}

void RunNormalization::normalize_batch(Matrix& observations) {
  if (!statistics_) return;
  set_policy_moments(statistics_->moments());
  policy_scaling_.apply_rows(observations);
}

void RunNormalization::save(CheckpointState& state) const {
  if (!statistics_) return;
  state.observation_moments = statistics_->moments().save();
  state.policy_observation_moments = policy_moments_.save();
}

void RunNormalization::restore(const CheckpointState& state) {
  if (!statistics_ || state.observation_moments.empty()) return;
  statistics_->restore(load_moments(state.observation_moments, size_, "observation statistics"));
  set_policy_moments(load_moments(state.policy_observation_moments, size_, "policy's observation statistics"));
}

void RunNormalization::adopt(const TransferResult& transfer) {
  if (transfer.checkpoint.empty()) return;
  const bool source_normalized = !transfer.policy_observation_moments.empty();
  if (source_normalized != (statistics_ != nullptr))
    throw TransferError("transfer.from: " + transfer.checkpoint.string() + " was trained " +
                        (source_normalized ? "with" : "without") + " runner.normalize_observations and this run " +
                        (source_normalized ? "is not" : "is") +
                        ": the transferred parameters would see observations scaled otherwise");
  if (!statistics_) return;
  try {
    set_policy_moments(ObservationMoments::load(transfer.policy_observation_moments, size_));
  } catch (const SerializationError& e) {
    throw TransferError("transfer.from: " + transfer.checkpoint.string() + ": " + e.what());
  }
  statistics_->restore(policy_moments_);
}

ObservationScaling checkpoint_policy_scaling(const CheckpointState& state, const Settings& runner, int observation_size) {
  if (state.policy_observation_moments.empty()) return {};
  return load_moments(state.policy_observation_moments, observation_size, "policy's observation statistics")
      .scaling(static_cast<float>(runner.get_float("observation_clip")));
}

}  // namespace ho2
