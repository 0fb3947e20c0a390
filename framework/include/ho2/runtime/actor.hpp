#pragma once
// One actor: a simulator instance, a policy copy and the episode being recorded.
// Seeds derive from the experiment seed, the actor's index and its episode count,
// so a run is reproducible whatever the thread timing (in sync mode, exactly).
#include <cstdint>
#include <string>
#include <vector>

#include "ho2/plugin_ptr.hpp"
#include "ho2/rng.hpp"
#include "ho2/runtime/acting_policy.hpp"
#include "ho2/runtime/episode_sink.hpp"
#include "ho2/runtime/replay.hpp"
#include "ho2/simulator.hpp"

namespace ho2 {

class Experiment;

// Counters an actor accumulates; the trainer drains them into metrics rows.
struct ActorStats {
  std::int64_t steps = 0;
  std::int64_t episodes = 0;
  std::int64_t option_changes = 0;  // steps whose option differs from the previous step's
  std::int64_t blowups = 0;         // episodes cut by a physics blow-up
  double return_sum = 0;            // of finished episodes, active task's reward
  double success_sum = 0;

  ActorStats& operator+=(const ActorStats& s) {
    steps += s.steps;
    episodes += s.episodes;
    option_changes += s.option_changes;
    blowups += s.blowups;
    return_sum += s.return_sum;
    success_sum += s.success_sum;
    return *this;
  }
};

class Actor {
 public:
  // `index` numbers the actor among all of the run's actors (its seeds derive from
  // it); its finished episodes go to `sink`.
  Actor(const Experiment& experiment, int index, EpisodeSink& sink);

  // One environment step. At an episode boundary it first starts a new episode; a
  // step that ends the episode sends it to the sink and leaves the actor at a
  // boundary (so a trainer can drain all actors before a checkpoint). A non-finite
  // observation or reward ends the episode as a blow-up (that step never enters the
  // replay); a simulator that throws becomes a PluginFault naming it.
  void step();
  // True between the end of an episode and the start of the next.
  bool at_episode_boundary() const { return !in_episode_; }

  ActingPolicy& policy() { return policy_; }
  ActorStats take_stats();

  // Checkpoint state: RNG and episode counter (episodes in progress are not saved:
  // a resumed actor starts a fresh episode).
  std::array<std::uint64_t, 4> rng_state() const { return rng_.state(); }
  std::int64_t episode_count() const { return episode_count_; }
  void restore(const std::array<std::uint64_t, 4>& rng_state, std::int64_t episode_count);
  // Before the first step: its stream split once more by `env_steps`, so an actor that
  // joins a run resumed at `env_steps` (an actor rank's) repeats no episode seed.
  void start_stream_at(std::int64_t env_steps) { rng_ = rng_.split(static_cast<std::uint64_t>(env_steps)); }

 private:
  void begin_episode();
  void record_observation();
  void end_episode();
  void end_episode_as_blowup();

  int index_;
  int num_tasks_;
  std::string task_schedule_;
  std::string simulator_plugin_;  // its name, for faults
  EpisodeSink& sink_;
  PluginPtr<Simulator> sim_;
  ActingPolicy policy_;
  Rng rng_;
  std::int64_t episode_count_ = 0;
  bool in_episode_ = false;
  Episode episode_;
  OptionState option_state_;
  std::vector<float> observation_, action_, rewards_;
  std::vector<std::uint8_t> pixels_;  // the camera images of observation_
  double episode_return_ = 0;
  bool episode_success_ = false;
  int previous_option_ = -1;
  ActorStats stats_;
};

}  // namespace ho2
