#include "ho2/runtime/episode_sink.hpp"

#include "ho2/runtime/observation_normalizer.hpp"

namespace ho2 {

void ReplayIntake::deliver(const Episode& episode) {
  replay_.append(episode);
  if (statistics_) statistics_->record(episode.observations);
}

}  // namespace ho2
