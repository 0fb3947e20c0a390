#pragma once
// The Optimizer interface: one learner step on a batch of replayed segments.
//
// The optimizer owns everything it learns besides the policy (critics, target
// networks, duals, Adam state); the runtime owns the online policy and reads its
// parameters to refresh the actors.
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ho2/ad/tape.hpp"
#include "ho2/env_spec.hpp"

namespace ho2 {

class PolicyHead;
class InferenceEngine;

// B segments of T steps, time-major (row r = t * B + b). Observations have T + 1
// steps so that the last transition can bootstrap.
struct SegmentBatch {
  int steps = 0;                 // T
  int batch = 0;                 // B
  Matrix observations;           // (T+1)*B x observation_size
  Matrix actions;                // T*B x action_size
  Matrix rewards;                // T*B x num_tasks: every task's reward
  std::vector<int> options;      // T*B executed options (0 for flat policies)
  std::vector<float> discounts;  // T*B: 0 where the episode terminated at this step, else 1
  std::vector<float> valid;      // T*B: 0 for padding past the end of an episode
  std::vector<int> tasks;        // B: the task that generated each segment
  // T*B: log pi_L(a_t | s_t, o_t) of the acting policy for the executed option, or
  // empty when the actors did not record it. Retrace's off-policy correction (mpo
  // critic_target = "retrace") needs this behaviour density.
  std::vector<float> behaviour_log_probs;
};

using Metrics = std::vector<std::pair<std::string, double>>;

// One metric an optimizer reports: a metrics.csv column name (lowercase letters,
// digits and underscores, starting with a letter) and what it measures, in one line.
struct MetricInfo {
  std::string name;
  std::string meaning;
};

// What an optimizer works on. The references outlive the optimizer.
struct OptimizerContext {
  const EnvSpec* env = nullptr;
  PolicyHead* policy = nullptr;         // online policy, updated in place
  PolicyHead* target_policy = nullptr;  // same architecture; the optimizer keeps it in sync
  InferenceEngine* inference = nullptr;
  std::uint64_t seed = 0;
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;

  // The metrics every step() returns, in this order; metrics.csv gets one column per
  // name after the runtime's own. The list never changes during the optimizer's life.
  virtual std::vector<MetricInfo> metric_info() const = 0;

  // One learner step; returns exactly the metrics of metric_info(), names and order
  // included (losses, KLs, duals, mean Q, ...), each finite.
  virtual Metrics step(const SegmentBatch& batch) = 0;

  // Everything besides the online policy that a resumed run needs (critics, target
  // networks, duals, optimizer moments, counters, RNG state). `load` throws
  // ho2::SerializationError on a truncated or mismatched stream.
  virtual void save(std::ostream& out) const = 0;
  virtual void load(std::istream& in) = 0;
};

}  // namespace ho2
