#include "actor_pool.hpp"

#include <chrono>
#include <iostream>
#include <optional>
#include <thread>

#include "faults.hpp"

namespace ho2 {

ActorPool::ActorPool(const Experiment& experiment, int count, int first_index, EpisodeSink& sink, std::string steps_of)
    : since_refresh_(static_cast<std::size_t>(count), 0), acting_version_(static_cast<std::size_t>(count), -1),
      steps_of_(std::move(steps_of)) {
  for (int i = 0; i < count; ++i) {
    actors_.push_back(std::make_unique<Actor>(experiment, first_index + i, sink));
    locks_.push_back(std::make_unique<ActorLock>());
  }
}

void ActorPool::refresh(std::size_t i, const PolicyStore& policy, std::int64_t refresh_every) {
  if (acting_version_[i] >= 0 && ++since_refresh_[i] < refresh_every) return;
  since_refresh_[i] = 0;
  acting_version_[i] = policy.copy_to(actors_[i]->policy());
}

void ActorPool::step(std::size_t i, std::int64_t step, const PolicyStore& policy, std::int64_t refresh_every) {
  refresh(i, policy, refresh_every);
  std::optional<Watchdog::Call> call;
  if (watchdog_) call.emplace(*watchdog_, i, step);
  try {
    actors_[i]->step();
  } catch (...) {
    rethrow_with("actor " + std::to_string(i) + " at env step " + std::to_string(step) + steps_of_ + ": ", "");
  }
}

void ActorPool::run_thread(std::size_t i, ActorHost& host, const PolicyStore& policy, std::int64_t refresh_every) {
  while (!host.stopping()) {
    const ActorHost::Claim claim = host.claim();
    if (claim.kind == ActorHost::Claim::Done) return;
    if (claim.kind == ActorHost::Claim::Wait) {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      continue;
    }
    {
      std::lock_guard lock(locks_[i]->mutex);
      try {
        step(i, claim.step, policy, refresh_every);
      } catch (...) {
        host.actor_failed();
        return;
      }
    }
    locks_[i]->let_main_thread_in();
    host.stepped(i, acting_version_[i]);
  }
}

ActorStats ActorPool::drain_stats() {
  ActorStats sum;
  for (std::size_t i = 0; i < actors_.size(); ++i) {
    const auto lock = locks_[i]->take();
    sum += actors_[i]->take_stats();
  }
  return sum;
}

bool ActorPool::all_at_boundary() const {
  for (const auto& a : actors_)
    if (!a->at_episode_boundary()) return false;
  return true;
}

void ActorPool::copy_policy(const PolicyStore& policy) {
  for (std::size_t i = 0; i < actors_.size(); ++i) {
    acting_version_[i] = policy.copy_to(actors_[i]->policy());
    since_refresh_[i] = 0;
  }
}

void ActorPool::save(CheckpointState& state) {
  for (std::size_t i = 0; i < actors_.size(); ++i) {
    const auto lock = locks_[i]->take();
    state.actor_rngs.push_back(actors_[i]->rng_state());
    state.actor_episodes.push_back(actors_[i]->episode_count());
  }
}

void ActorPool::start_streams_at(std::int64_t env_steps) {
  for (auto& a : actors_) a->start_stream_at(env_steps);
}

// (A run resumed with another actor count continues, but no longer equals an
// uninterrupted one.)
void ActorPool::restore(const CheckpointState& state) {
  const std::size_t kept = std::min(state.actor_rngs.size(), actors_.size());
  for (std::size_t i = 0; i < kept; ++i) actors_[i]->restore(state.actor_rngs[i], state.actor_episodes[i]);
  if (state.actor_rngs.size() != actors_.size())
    std::cerr << "resume: the checkpoint has " << state.actor_rngs.size() << " actors, this run " << actors_.size()
              << (actors_.size() > kept ? "; the new ones start fresh\n" : "; the others' random states are dropped\n");
}

}  // namespace ho2
