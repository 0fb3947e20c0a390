#include <algorithm>

#include "ho2/runtime/replay.hpp"

namespace ho2 {

std::vector<Episode> ReplayBuffer::stored_episodes() const {
  std::lock_guard lock(mutex_);
  std::vector<Episode> episodes;
  const std::int64_t oldest = std::max<std::int64_t>(0, head_ - capacity_);
  // Past a wrap the slot before `oldest` was overwritten: the episode that `oldest`
  // belongs to may have started there, so the first whole one follows its end.
  std::int64_t first = oldest == 0 ? 0 : episode_end_[static_cast<std::size_t>(wrap(oldest))] + 1;
  while (first < head_) {
    const std::int64_t end = episode_end_[static_cast<std::size_t>(wrap(first))];
    Episode& e = episodes.emplace_back();
    e.observation_size = obs_size_;
    e.image_bytes = image_bytes_;
    e.action_size = act_size_;
    e.num_tasks = num_tasks_;
    e.clear(task_[static_cast<std::size_t>(wrap(first))]);
    for (std::int64_t m = first; m <= end; ++m) {
      const std::size_t s = static_cast<std::size_t>(wrap(m));
      e.observations.insert(e.observations.end(), &obs_[s * obs_size_], &obs_[s * obs_size_] + obs_size_);
      e.images.insert(e.images.end(), pixels_.data() + s * image_bytes_, pixels_.data() + (s + 1) * image_bytes_);
      if (m == end) break;
      e.actions.insert(e.actions.end(), &act_[s * act_size_], &act_[s * act_size_] + act_size_);
      e.rewards.insert(e.rewards.end(), &rew_[s * num_tasks_], &rew_[s * num_tasks_] + num_tasks_);
      e.options.push_back(option_[s]);
      e.log_probs.push_back(log_prob_[s]);
      e.terminated = (flags_[s] & kTerminal) != 0;
    }
    first = end + 1;
  }
  return episodes;
}

}  // namespace ho2
