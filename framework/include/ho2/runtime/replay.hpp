#pragma once
// Replay of trajectory segments (HO2 paper, Table 3: capacity 2e6, sequence length 8).
//
// Episodes are appended whole, so an episode's steps are contiguous slots of a ring
// buffer: slot t holds (s_t, a_t, r_t of every task, o_t, flags) and one closing
// slot per episode holds only its last observation s_L. A segment of T steps
// starting at any action slot reads slots i .. i+T; steps past the episode's end
// are padding (valid = 0, discount 0), so segments never cross episodes.
// Storage is compact float (observations, actions, rewards), uint8 camera images
// (once per time step: s' of one step is s of the next), int16 options and one
// byte of flags per slot. Thread-safe: actors append while the learner samples.
#include <cstdint>
#include <iosfwd>
#include <mutex>
#include <vector>

#include "ho2/env_spec.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/rng.hpp"

namespace ho2 {

// One finished (or cut) episode as an actor records it.
struct Episode {
  int observation_size = 0;
  int action_size = 0;
  int num_tasks = 0;
  int image_bytes = 0;
  std::vector<float> observations;  // (L + 1) x observation_size
  std::vector<std::uint8_t> images;  // (L + 1) x image_bytes: each step's camera images
  std::vector<float> actions;       // L x action_size
  std::vector<float> rewards;       // L x num_tasks
  std::vector<int> options;         // L
  std::vector<float> log_probs;     // L: behaviour log-density of each action under its option
  bool terminated = false;          // the last step ended the MDP (no bootstrap)
  int task = 0;

  int length() const { return static_cast<int>(options.size()); }
  void clear(int first_task);
};

class ReplayBuffer {
 public:
  ReplayBuffer(const EnvSpec& env, std::int64_t capacity_slots);

  // Appends an episode, overwriting the oldest slots when full. Episodes longer than
  // the capacity are rejected (std::invalid_argument).
  void append(const Episode& episode);

  // Fills `batch` with `batch_size` segments of `steps` steps drawn uniformly over
  // the stored steps; its observation rows are network inputs (EnvSpec::input_size:
  // images as values / 255). Requires at least one stored step.
  void sample(int steps, int batch_size, Rng& rng, SegmentBatch& batch) const;

  std::int64_t transitions() const;  // action slots currently stored
  // The whole episodes stored, oldest first, as they were appended (log_probs
  // included). Once the ring has wrapped, the oldest episode may have lost its first
  // slots and is left out. For checks and exports; copies the data.
  std::vector<Episode> stored_episodes() const;
  std::int64_t capacity() const { return capacity_; }
  // Memory one slot takes (a transition costs one slot: s' is the next slot's s).
  std::int64_t bytes_per_slot() const { return bytes_per_slot_; }
  static std::int64_t bytes_per_slot(const EnvSpec& env);

  // Whole-buffer persistence (checkpoints with the replay).
  void save(std::ostream& out) const;
  // Refuses (SerializationError) an archive of another shape or capacity, or one
  // whose slots are inconsistent or hold an option index outside [0, num_options);
  // the buffer is unchanged then. The default admits every index a slot can hold.
  static constexpr int kAnyOption = 1 << 15;
  void load(std::istream& in, int num_options = kAnyOption);

 private:
  static constexpr std::uint8_t kAction = 1;      // slot holds an action (else closing slot)
  static constexpr std::uint8_t kTerminal = 2;    // the MDP ended after this action
  static constexpr std::uint8_t kValid = 4;       // slot written

  std::int64_t wrap(std::int64_t i) const { return i % capacity_; }
  // Throws SerializationError unless loaded arrays hold what append() could have
  // written up to `head`: the sampler follows their flags and episode ends blindly.
  void check_loaded(std::int64_t head, std::int64_t action_slots, const std::vector<std::uint8_t>& flags,
                    const std::vector<std::int64_t>& episode_end, const std::vector<std::int32_t>& task,
                    const std::vector<std::int16_t>& option, int num_options) const;

  int obs_size_, image_bytes_, act_size_, num_tasks_;
  std::int64_t capacity_;
  std::int64_t bytes_per_slot_;
  std::vector<float> obs_, act_, rew_;
  std::vector<std::uint8_t> pixels_;
  std::vector<std::int16_t> option_;
  std::vector<float> log_prob_;
  std::vector<std::uint8_t> flags_;
  // Per slot: monotonic index of its episode's closing slot. Slots overwritten by
  // newer episodes carry the newer episode's end, so a reader never crosses into
  // another episode.
  std::vector<std::int64_t> episode_end_;
  std::vector<std::int32_t> task_;  // per slot: the task that generated it
  std::int64_t head_ = 0;                  // next slot to write (monotonic; wrap() for storage)
  std::int64_t action_slots_ = 0;
  mutable std::mutex mutex_;
};

}  // namespace ho2
