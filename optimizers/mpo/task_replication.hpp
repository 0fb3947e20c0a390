#pragma once
// Multi-task learning from shared replay (HO2 paper, B.2: every transition stores the
// rewards of all tasks): each replayed segment is learned once per task. The batch
// is replicated M times, segment b of copy m becoming segment m * B + b; the copy's
// rows carry task m, reward column m and, when the EnvSpec has an observation
// group "task", that group overwritten by the one-hot of m.
#include <vector>

#include "ho2/env_spec.hpp"
#include "ho2/optimizer.hpp"

namespace ho2::mpo {

// The rows a learner step works on: T + 1 observation steps, T transition steps
// of `batch` segments each, time-major.
struct LearnerRows {
  int steps = 0;
  int batch = 0;
  Matrix observations;         // (T+1)*batch x obs
  Matrix actions;              // T*batch x A
  std::vector<float> reward;   // T*batch: the reward of the row's task
  std::vector<int> options;    // T*batch executed options
  std::vector<float> discounts;
  std::vector<float> valid;
  std::vector<float> behaviour_log_probs;  // T*batch, or empty
  std::vector<int> task;       // (T+1)*batch: the task of each row
};

// Fills `out` (buffers reused across calls) from `in`. Single-task specs use the
// batch as it is, with the segments' own tasks.
void replicate_tasks(const SegmentBatch& in, const EnvSpec& env, LearnerRows& out);

}  // namespace ho2::mpo
