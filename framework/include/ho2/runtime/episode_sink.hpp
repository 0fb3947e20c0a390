#pragma once
// Where an actor's finished episodes go: the replay of its own process (with the
// observation statistics beside it), or, on an actor rank of a distributed run, the
// message queue to the learner's rank (docs/distributed.md).
#include "ho2/runtime/replay.hpp"

namespace ho2 {

class ObservationStatistics;

class EpisodeSink {
 public:
  virtual ~EpisodeSink() = default;
  // Called from actor threads at once: implementations lock what they share.
  virtual void deliver(const Episode& episode) = 0;
};

// The learner's intake: the replay, and the statistics of runner.normalize_observations
// when they are on (null otherwise).
class ReplayIntake final : public EpisodeSink {
 public:
  ReplayIntake(ReplayBuffer& replay, ObservationStatistics* statistics) : replay_(replay), statistics_(statistics) {}
  void deliver(const Episode& episode) override;

 private:
  ReplayBuffer& replay_;
  ObservationStatistics* statistics_;
};

}  // namespace ho2
