#pragma once
// The learner of a run: the online and the target policy, the optimizer, and the
// random stream that draws its batches from the replay. It steps under its own lock
// (a checkpoint takes it for a consistent state), publishes the online policy to the
// actors' PolicyStore, and averages its optimizer's declared metrics over the steps
// of each metrics row.
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "faults.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/rng.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/replay.hpp"
#include "policy_store.hpp"
#include "run_normalization.hpp"
#include "watchdog.hpp"

namespace ho2 {

// Loads a checkpoint's serialised parameters; a CheckpointError naming `what` when
// they do not fit the experiment's policy.
void load_checkpoint_parameters(ParameterSet& parameters, const std::string& blob, const char* what);

class Learner {
 public:
  // Applies the experiment's [transfer] (a fresh run also adopts the source's
  // observation moments) before the target policy and the optimizer see the policy.
  Learner(const Experiment& experiment, const ReplayBuffer& replay, RunNormalization& normalization, bool resuming);

  const std::string& plugin() const { return plugin_; }
  const std::vector<MetricInfo>& metric_info() const { return metric_info_; }
  std::int64_t steps() const { return steps_.load(); }
  int num_options() const { return policy_->num_options(); }

  // One optimizer step on a batch drawn from the replay, watched at the watchdog's
  // `place`. A step that throws, or leaves a metric or a parameter non-finite, is a
  // PluginFault, raised before anything (actors, checkpoints) sees its result; with
  // `failure` (async) it is recorded there before the step's lock is released, so a
  // checkpoint waiting for the lock sees it.
  void step(Watchdog& watchdog, std::size_t place, FirstFailure* failure = nullptr);
  // The online policy, with the scaling its latest batch was normalised with.
  void publish(PolicyStore& store) const;
  // The mean of each declared metric since the previous call (none before a step).
  std::map<std::string, double> take_metric_means();

  // A failure already raised (`failure`) or a non-finite parameter: no checkpoint.
  void save(CheckpointState& state, const FirstFailure& failure);
  void restore(const CheckpointState& state);

 private:
  void step_locked(Watchdog& watchdog, std::size_t place);
  std::string at(std::int64_t step) const { return "the learner at learner step " + std::to_string(step); }

  const Experiment& experiment_;
  const ReplayBuffer& replay_;
  RunNormalization& normalization_;
  int segment_length_, batch_size_;
  std::string plugin_;
  PluginPtr<PolicyHead> policy_, target_policy_;
  PluginPtr<InferenceEngine> inference_;
  PluginPtr<Optimizer> optimizer_;
  std::vector<MetricInfo> metric_info_;  // the optimizer's: the last columns of metrics.csv
  Rng rng_;
  SegmentBatch batch_;
  std::atomic<std::int64_t> steps_{0};  // written by the learner's thread, read by others
  std::mutex step_mutex_;               // held for each step
  std::mutex metrics_mutex_;
  std::map<std::string, double> metric_sums_;
  std::int64_t metric_count_ = 0;
};

}  // namespace ho2
