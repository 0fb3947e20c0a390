#include "ho2/runtime/actor.hpp"

#include "faults.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/sim/action.hpp"

namespace ho2 {

Actor::Actor(const Experiment& experiment, int index, EpisodeSink& sink)
    : index_(index), num_tasks_(experiment.env().num_tasks()),
      task_schedule_(experiment.config().runner.get_string("task_schedule")),
      simulator_plugin_(experiment.config().simulator.plugin), sink_(sink), sim_(experiment.make_simulator()),
      policy_(experiment), rng_(Rng(experiment.seed()).split(1000 + index)) {
  const EnvSpec& env = experiment.env();
  episode_.observation_size = env.observation_size;
  episode_.image_bytes = env.image_bytes;
  episode_.action_size = env.action_size;
  episode_.num_tasks = env.num_tasks();
  observation_.resize(static_cast<std::size_t>(env.observation_size));
  pixels_.resize(static_cast<std::size_t>(env.image_bytes));
  action_.resize(static_cast<std::size_t>(env.action_size));
  rewards_.resize(static_cast<std::size_t>(env.num_tasks()));
}

void Actor::begin_episode() {
  const int task = task_schedule_ == "round_robin"
                       ? static_cast<int>((episode_count_ * 7919 + index_) % num_tasks_)
                       : static_cast<int>(rng_.next() % static_cast<std::uint64_t>(num_tasks_));
  const std::uint64_t seed = rng_.next();
  ++episode_count_;
  episode_.clear(task);
  try {
    sim_->reset(seed, task, observation_);
    if (!pixels_.empty()) sim_->observe_images(pixels_);
  } catch (const std::exception& e) {
    throw plugin_threw("", "simulator", simulator_plugin_, pixels_.empty() ? "reset" : "reset or observe_images", e);
  }
  option_state_ = OptionState{};
  previous_option_ = -1;
  episode_return_ = 0;
  episode_success_ = false;
  in_episode_ = true;
  if (!all_finite(observation_)) {
    end_episode_as_blowup();
    return;
  }
  record_observation();
}

void Actor::step() {
  if (!in_episode_) begin_episode();
  if (!in_episode_) return;  // the first observation was not finite
  const ActingPolicy::Choice choice = policy_.act({observation_, pixels_}, episode_.task, option_state_, rng_, false, action_);
  const int option = choice.option;
  StepResult r;
  try {
    r = sim_->step(action_, observation_, rewards_);
    if (!pixels_.empty()) sim_->observe_images(pixels_);
  } catch (const std::exception& e) {
    throw plugin_threw("", "simulator", simulator_plugin_, pixels_.empty() ? "step" : "step or observe_images", e);
  }
  ++stats_.steps;
  if (!all_finite(observation_) || !all_finite(rewards_)) {
    end_episode_as_blowup();
    return;
  }
  episode_.actions.insert(episode_.actions.end(), action_.begin(), action_.end());
  episode_.rewards.insert(episode_.rewards.end(), rewards_.begin(), rewards_.end());
  episode_.options.push_back(option);
  episode_.log_probs.push_back(choice.log_prob);
  record_observation();
  if (previous_option_ >= 0 && option != previous_option_) ++stats_.option_changes;
  previous_option_ = option;
  episode_return_ += rewards_[static_cast<std::size_t>(episode_.task)];
  episode_success_ = episode_success_ || r.success;
  if (r.terminated || r.truncated) {
    episode_.terminated = r.terminated;
    if (r.blew_up) ++stats_.blowups;
    end_episode();
  }
}

void Actor::record_observation() {
  episode_.observations.insert(episode_.observations.end(), observation_.begin(), observation_.end());
  episode_.images.insert(episode_.images.end(), pixels_.begin(), pixels_.end());
}

void Actor::end_episode() {
  sink_.deliver(episode_);
  ++stats_.episodes;
  stats_.return_sum += episode_return_;
  stats_.success_sum += episode_success_ ? 1.0 : 0.0;
  in_episode_ = false;
}

// The simulator broke its contract (observations and rewards always finite) without
// reporting a blow-up itself. The episode ends as one: the steps before the
// non-finite one go to the replay, truncated (bootstrapped, as a reported blow-up
// is); the non-finite values never do, and the policy never sees them.
void Actor::end_episode_as_blowup() {
  ++stats_.blowups;
  episode_.terminated = false;
  end_episode();
}

ActorStats Actor::take_stats() {
  ActorStats out = stats_;
  stats_ = ActorStats{};
  return out;
}

void Actor::restore(const std::array<std::uint64_t, 4>& rng_state, std::int64_t episode_count) {
  rng_.set_state(rng_state);
  episode_count_ = episode_count;
  in_episode_ = false;
}

}  // namespace ho2
