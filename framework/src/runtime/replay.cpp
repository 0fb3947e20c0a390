#include "ho2/runtime/replay.hpp"

#include <algorithm>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>

#include "ho2/ad/serialization.hpp"

namespace ho2 {

void Episode::clear(int first_task) {
  observations.clear();
  images.clear();
  actions.clear();
  rewards.clear();
  options.clear();
  log_probs.clear();
  terminated = false;
  task = first_task;
}

namespace {

// The monotonic index of storage slot s: the newest write that landed there.
std::int64_t monotonic_index(std::int64_t slot, std::int64_t head, std::int64_t capacity) {
  const std::int64_t behind = ((head - 1 - slot) % capacity + capacity) % capacity;  // head - 1: newest slot
  return head - 1 - behind;
}

// More slots than any run writes (2^53), so adding an episode to head cannot overflow.
constexpr std::int64_t kMaxHead = std::int64_t(1) << 53;

}  // namespace

ReplayBuffer::ReplayBuffer(const EnvSpec& env, std::int64_t capacity_slots)
    : obs_size_(env.observation_size), image_bytes_(env.image_bytes), act_size_(env.action_size), num_tasks_(env.num_tasks()),
      capacity_(capacity_slots), bytes_per_slot_(bytes_per_slot(env)) {
  if (capacity_ < 2) throw std::invalid_argument("replay capacity must be at least 2 slots");
  obs_.resize(static_cast<std::size_t>(capacity_ * obs_size_));
  pixels_.resize(static_cast<std::size_t>(capacity_ * image_bytes_));
  act_.resize(static_cast<std::size_t>(capacity_ * act_size_));
  rew_.resize(static_cast<std::size_t>(capacity_ * num_tasks_));
  option_.resize(static_cast<std::size_t>(capacity_));
  log_prob_.resize(static_cast<std::size_t>(capacity_));
  flags_.resize(static_cast<std::size_t>(capacity_));
  episode_end_.resize(static_cast<std::size_t>(capacity_));
  task_.resize(static_cast<std::size_t>(capacity_));
}

std::int64_t ReplayBuffer::bytes_per_slot(const EnvSpec& env) {
  return static_cast<std::int64_t>(sizeof(float)) * (env.observation_size + env.action_size + env.num_tasks() + 1) +
         env.image_bytes + sizeof(std::int16_t) + sizeof(std::uint8_t) + sizeof(std::int64_t) + sizeof(std::int32_t);
}



void ReplayBuffer::append(const Episode& e) {
  const int length = e.length();
  if (length == 0) return;
  if (length + 1 > capacity_) throw std::invalid_argument("episode longer than the replay capacity");
  if (e.observation_size != obs_size_ || e.image_bytes != image_bytes_ || e.action_size != act_size_ ||
      e.num_tasks != num_tasks_ || e.images.size() != static_cast<std::size_t>(length + 1) * image_bytes_)
    throw std::invalid_argument("episode shape does not match the replay");
  std::lock_guard lock(mutex_);
  const std::int64_t end = head_ + length;  // the closing slot
  for (int t = 0; t <= length; ++t) {
    const std::size_t s = static_cast<std::size_t>(wrap(head_ + t));
    if (flags_[s] & kAction) --action_slots_;
    std::memcpy(&obs_[s * obs_size_], &e.observations[static_cast<std::size_t>(t) * obs_size_], sizeof(float) * obs_size_);
    if (image_bytes_ > 0)
      std::memcpy(pixels_.data() + s * image_bytes_, &e.images[static_cast<std::size_t>(t) * image_bytes_], image_bytes_);
    std::uint8_t f = kValid;
    if (t < length) {
      f |= kAction;
      if (t + 1 == length && e.terminated) f |= kTerminal;
      std::memcpy(&act_[s * act_size_], &e.actions[static_cast<std::size_t>(t) * act_size_], sizeof(float) * act_size_);
      std::memcpy(&rew_[s * num_tasks_], &e.rewards[static_cast<std::size_t>(t) * num_tasks_], sizeof(float) * num_tasks_);
      option_[s] = static_cast<std::int16_t>(e.options[static_cast<std::size_t>(t)]);
      log_prob_[s] = e.log_probs.empty() ? 0.f : e.log_probs[static_cast<std::size_t>(t)];
      ++action_slots_;
    } else {
      option_[s] = 0;
    }
    flags_[s] = f;
    episode_end_[s] = end;
    task_[s] = e.task;
  }
  head_ = end + 1;
}

std::int64_t ReplayBuffer::transitions() const {
  std::lock_guard lock(mutex_);
  return action_slots_;
}

void ReplayBuffer::sample(int steps, int batch_size, Rng& rng, SegmentBatch& b) const {
  std::lock_guard lock(mutex_);
  if (action_slots_ == 0) throw std::logic_error("replay is empty");
  const std::int64_t written = std::min(head_, capacity_);
  b.steps = steps;
  b.batch = batch_size;
  const int rows = steps * batch_size;
  b.observations.resize((steps + 1) * batch_size, obs_size_ + image_bytes_);
  b.actions.resize(rows, act_size_);
  b.rewards.resize(rows, num_tasks_);
  b.options.assign(static_cast<std::size_t>(rows), 0);
  b.behaviour_log_probs.assign(static_cast<std::size_t>(rows), 0.f);
  b.discounts.assign(static_cast<std::size_t>(rows), 0.f);
  b.valid.assign(static_cast<std::size_t>(rows), 0.f);
  b.tasks.assign(static_cast<std::size_t>(batch_size), 0);
  for (int j = 0; j < batch_size; ++j) {
    std::int64_t start = 0;
    do {  // rejection: closing slots are about one in an episode's length
      start = static_cast<std::int64_t>(rng.uniform() * static_cast<double>(written));
    } while (!(flags_[static_cast<std::size_t>(start)] & kAction));
    const std::int64_t first = monotonic_index(start, head_, capacity_);
    const std::int64_t end = episode_end_[static_cast<std::size_t>(start)];
    b.tasks[static_cast<std::size_t>(j)] = task_[static_cast<std::size_t>(start)];
    for (int t = 0; t <= steps; ++t) {
      // Past the closing slot the last observation repeats (padding).
      const std::size_t s = static_cast<std::size_t>(wrap(std::min(first + t, end)));
      float* row = b.observations.row(t * batch_size + j).data();
      std::memcpy(row, &obs_[s * obs_size_], sizeof(float) * obs_size_);
      pixels_to_input(std::span(pixels_.data() + s * image_bytes_, static_cast<std::size_t>(image_bytes_)), row + obs_size_);
      if (t == steps) break;
      const int r = t * batch_size + j;
      if (first + t < end) {
        std::memcpy(b.actions.row(r).data(), &act_[s * act_size_], sizeof(float) * act_size_);
        std::memcpy(b.rewards.row(r).data(), &rew_[s * num_tasks_], sizeof(float) * num_tasks_);
        b.options[static_cast<std::size_t>(r)] = option_[s];
        b.behaviour_log_probs[static_cast<std::size_t>(r)] = log_prob_[s];
        b.valid[static_cast<std::size_t>(r)] = 1.f;
        b.discounts[static_cast<std::size_t>(r)] = (flags_[s] & kTerminal) ? 0.f : 1.f;
      } else {
        b.actions.row(r).setZero();
        b.rewards.row(r).setZero();
      }
    }
  }
}

namespace {
constexpr char kReplayMagic[8] = {'H', 'O', '2', 'R', 'P', 'L', 'Y', '2'};

template <class V>
void write_vector(std::ostream& out, const V& v) {
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(v[0])));
}
template <class V>
void read_vector(std::istream& in, V& v) {
  if (!in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(v[0]))))
    throw SerializationError("replay data is truncated");
}
template <class T>
void write_pod(std::ostream& out, T v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
T read_pod(std::istream& in) {
  T v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) throw SerializationError("replay header is truncated");
  return v;
}
}  // namespace

void ReplayBuffer::save(std::ostream& out) const {
  std::lock_guard lock(mutex_);
  out.write(kReplayMagic, sizeof kReplayMagic);
  for (std::int64_t v : {std::int64_t{obs_size_}, std::int64_t{image_bytes_}, std::int64_t{act_size_}, std::int64_t{num_tasks_}, capacity_, head_,
                         action_slots_})
    write_pod(out, v);
  write_vector(out, obs_);
  write_vector(out, pixels_);
  write_vector(out, act_);
  write_vector(out, rew_);
  write_vector(out, option_);
  write_vector(out, log_prob_);
  write_vector(out, flags_);
  write_vector(out, episode_end_);
  write_vector(out, task_);
  if (!out) throw SerializationError("writing the replay failed");
}

void ReplayBuffer::load(std::istream& in, int num_options) {
  char magic[sizeof kReplayMagic];
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kReplayMagic, sizeof magic) != 0)
    throw SerializationError("not a replay archive");
  const auto o = read_pod<std::int64_t>(in), p = read_pod<std::int64_t>(in), a = read_pod<std::int64_t>(in),
             n = read_pod<std::int64_t>(in), c = read_pod<std::int64_t>(in);
  if (o != obs_size_ || p != image_bytes_ || a != act_size_ || n != num_tasks_ || c != capacity_)
    throw SerializationError("replay archive has another shape or capacity than this experiment");
  const auto head = read_pod<std::int64_t>(in), slots = read_pod<std::int64_t>(in);
  // Read into fresh arrays so that a truncated archive leaves this buffer untouched.
  auto obs = obs_, act = act_, rew = rew_;
  auto pixels = pixels_;
  auto option = option_;
  auto log_prob = log_prob_;
  auto flags = flags_;
  auto episode_end = episode_end_;
  auto task = task_;
  read_vector(in, obs);
  read_vector(in, pixels);
  read_vector(in, act);
  read_vector(in, rew);
  read_vector(in, option);
  read_vector(in, log_prob);
  read_vector(in, flags);
  read_vector(in, episode_end);
  read_vector(in, task);
  check_loaded(head, slots, flags, episode_end, task, option, num_options);
  std::lock_guard lock(mutex_);
  obs_.swap(obs);
  pixels_.swap(pixels);
  act_.swap(act);
  rew_.swap(rew);
  option_.swap(option);
  log_prob_.swap(log_prob);
  flags_.swap(flags);
  episode_end_.swap(episode_end);
  task_.swap(task);
  head_ = head;
  action_slots_ = slots;
}

void ReplayBuffer::check_loaded(std::int64_t head, std::int64_t action_slots, const std::vector<std::uint8_t>& flags,
                                const std::vector<std::int64_t>& episode_end, const std::vector<std::int32_t>& task,
                                const std::vector<std::int16_t>& option, int num_options) const {
  const auto corrupt = [](const std::string& what) { throw SerializationError("replay archive is corrupt: " + what); };
  const auto bad_slot = [&](std::int64_t s, const std::string& what) { corrupt("slot " + std::to_string(s) + " " + what); };
  if (head < 0 || head > kMaxHead) corrupt("next slot " + std::to_string(head));
  const std::int64_t written = std::min(head, capacity_);
  std::int64_t actions = 0;
  for (std::int64_t s = 0; s < capacity_; ++s) {
    const auto i = static_cast<std::size_t>(s);
    const std::uint8_t f = flags[i];
    if (s >= written) {
      if (f != 0) bad_slot(s, "is marked although nothing was written there");
      continue;
    }
    if ((f & ~(kAction | kTerminal | kValid)) != 0 || !(f & kValid) || ((f & kTerminal) && !(f & kAction)))
      bad_slot(s, "has the flags " + std::to_string(f));
    if (task[i] < 0 || task[i] >= num_tasks_) bad_slot(s, "has the task " + std::to_string(task[i]));
    const std::int64_t at = monotonic_index(s, head, capacity_), end = episode_end[i];
    if (!(f & kAction)) {
      if (end != at) bad_slot(s, "closes an episode that ends at " + std::to_string(end));
      continue;
    }
    ++actions;
    if (option[i] < 0 || option[i] >= num_options) bad_slot(s, "has the option " + std::to_string(option[i]));
    // The episode's closing slot comes after this one and was written.
    if (end <= at || end >= head) bad_slot(s, "belongs to an episode ending at " + std::to_string(end));
    const auto closing = static_cast<std::size_t>(wrap(end));
    if ((flags[closing] & kAction) || episode_end[closing] != end) bad_slot(s, "has no closing slot");
  }
  if (actions != action_slots)
    corrupt(std::to_string(action_slots) + " transitions declared, " + std::to_string(actions) + " stored");
}

}  // namespace ho2
