// Replay: segments never cross episodes (padding is masked), every task's reward
// is stored, wrap-around keeps segments consistent, save/load round-trips.
#include <doctest/doctest.h>

#include <map>
#include <sstream>

#include "ho2/ad/serialization.hpp"
#include "ho2/runtime/replay.hpp"

using namespace ho2;

namespace {

EnvSpec small_env() {
  EnvSpec env;
  env.groups = {{"proprio", 0, 2}};
  env.observation_size = 2;
  env.action_size = 1;
  env.action_low = {-1};
  env.action_high = {1};
  env.task_names = {"a", "b", "c"};
  env.max_episode_steps = 100;
  return env;
}

// Episode `id` of `length` steps: observation (id, t), action id*1000 + t, rewards
// (t, 10 t, 100 t) so every value tells where it came from.
Episode make_episode(int id, int length, bool terminated) {
  Episode e;
  e.observation_size = 2;
  e.action_size = 1;
  e.num_tasks = 3;
  e.task = id % 3;
  for (int t = 0; t <= length; ++t) {
    e.observations.push_back(static_cast<float>(id));
    e.observations.push_back(static_cast<float>(t));
    if (t == length) break;
    e.actions.push_back(static_cast<float>(id * 1000 + t));
    e.rewards.insert(e.rewards.end(), {static_cast<float>(t), 10.f * t, 100.f * t});
    e.options.push_back(t % 4);
    e.log_probs.push_back(-0.5f * t);
  }
  e.terminated = terminated;
  return e;
}

// Checks every segment of a batch against the episode it claims to come from.
void check_batch(const SegmentBatch& b, const std::map<int, int>& lengths, const std::map<int, bool>& terminated) {
  for (int j = 0; j < b.batch; ++j) {
    const int id = static_cast<int>(b.observations(j, 0));
    REQUIRE(lengths.count(id) == 1);
    const int length = lengths.at(id);
    const int t0 = static_cast<int>(b.observations(j, 1));
    CHECK(b.tasks[static_cast<std::size_t>(j)] == id % 3);
    for (int t = 0; t <= b.steps; ++t) {
      const int row = t * b.batch + j;
      const int step = std::min(t0 + t, length);  // padding repeats the last observation
      CHECK(b.observations(row, 0) == id);
      CHECK(b.observations(row, 1) == step);
      if (t == b.steps) break;
      const std::size_t r = static_cast<std::size_t>(row);
      if (t0 + t < length) {
        CHECK(b.valid[r] == 1.f);
        CHECK(b.actions(row, 0) == id * 1000 + t0 + t);
        CHECK(b.rewards(row, 0) == t0 + t);
        CHECK(b.rewards(row, 1) == 10.f * (t0 + t));
        CHECK(b.rewards(row, 2) == 100.f * (t0 + t));
        CHECK(b.options[r] == (t0 + t) % 4);
        CHECK(b.behaviour_log_probs[r] == -0.5f * (t0 + t));
        const bool last = t0 + t + 1 == length;
        CHECK(b.discounts[r] == (last && terminated.at(id) ? 0.f : 1.f));
      } else {
        CHECK(b.valid[r] == 0.f);
        CHECK(b.discounts[r] == 0.f);
      }
    }
  }
}

}  // namespace

TEST_CASE("segments stay inside their episode, pad and mask past its end") {
  ReplayBuffer replay(small_env(), 1000);
  std::map<int, int> lengths;
  std::map<int, bool> terminated;
  for (int id = 0; id < 20; ++id) {
    const int length = 1 + (id * 7) % 13;  // 1 .. 13 steps, some shorter than a segment
    lengths[id] = length;
    terminated[id] = id % 2 == 0;
    replay.append(make_episode(id, length, terminated[id]));
  }
  int total = 0;
  for (auto [id, l] : lengths) total += l;
  CHECK(replay.transitions() == total);
  Rng rng(3);
  SegmentBatch batch;
  for (int i = 0; i < 20; ++i) {
    replay.sample(8, 16, rng, batch);
    check_batch(batch, lengths, terminated);
  }
}

TEST_CASE("wrap-around overwrites the oldest episodes without mixing episodes") {
  ReplayBuffer replay(small_env(), 50);
  std::map<int, int> lengths;
  std::map<int, bool> terminated;
  for (int id = 0; id < 40; ++id) {
    lengths[id] = 3 + id % 9;
    terminated[id] = id % 3 == 0;
    replay.append(make_episode(id, lengths[id], terminated[id]));
  }
  CHECK(replay.transitions() < 50);
  Rng rng(5);
  SegmentBatch batch;
  for (int i = 0; i < 50; ++i) {
    replay.sample(5, 8, rng, batch);
    check_batch(batch, lengths, terminated);
    for (int j = 0; j < batch.batch; ++j) CHECK(batch.observations(j, 0) >= 30);  // only recent episodes remain
  }
}

TEST_CASE("sampling is uniform over stored steps") {
  ReplayBuffer replay(small_env(), 1000);
  replay.append(make_episode(0, 10, false));
  replay.append(make_episode(1, 30, false));
  Rng rng(9);
  SegmentBatch batch;
  int from_long = 0, n = 0;
  for (int i = 0; i < 200; ++i) {
    replay.sample(1, 50, rng, batch);
    for (int j = 0; j < batch.batch; ++j, ++n) from_long += batch.observations(j, 0) == 1 ? 1 : 0;
  }
  CHECK(static_cast<double>(from_long) / n == doctest::Approx(0.75).epsilon(0.05));
}

TEST_CASE("save and load round-trip; a truncated archive is rejected and changes nothing") {
  ReplayBuffer a(small_env(), 100), b(small_env(), 100);
  for (int id = 0; id < 6; ++id) a.append(make_episode(id, 5 + id, id % 2 == 1));
  std::stringstream stream;
  a.save(stream);
  const std::string bytes = stream.str();
  b.load(stream);
  CHECK(b.transitions() == a.transitions());
  Rng ra(1), rb(1);
  SegmentBatch x, y;
  a.sample(4, 10, ra, x);
  b.sample(4, 10, rb, y);
  CHECK(x.observations == y.observations);
  CHECK(x.actions == y.actions);
  CHECK(x.rewards == y.rewards);

  ReplayBuffer c(small_env(), 100);
  std::stringstream truncated(bytes.substr(0, bytes.size() / 2));
  CHECK_THROWS_AS(c.load(truncated), SerializationError);
  CHECK(c.transitions() == 0);
  ReplayBuffer other(small_env(), 64);
  std::stringstream again(bytes);
  CHECK_THROWS_AS(other.load(again), SerializationError);  // another capacity
}

TEST_CASE("bytes per transition are compact") {
  ReplayBuffer replay(small_env(), 10);
  // 2 obs + 1 action + 3 rewards + 1 log-prob floats, option, flags, episode end, task.
  CHECK(replay.bytes_per_slot() == 7 * 4 + 2 + 1 + 8 + 4);
}

TEST_CASE("camera images: stored once per time step as bytes, sampled as values / 255, saved and restored") {
  EnvSpec env = small_env();
  env.add_image("top", 2, 1, 3);  // 6 bytes
  ReplayBuffer replay(env, 64);
  CHECK(replay.bytes_per_slot() == ReplayBuffer::bytes_per_slot(small_env()) + 6);
  Episode e = make_episode(7, 5, false);
  e.image_bytes = 6;
  for (int t = 0; t <= 5; ++t)
    for (int i = 0; i < 6; ++i) e.images.push_back(static_cast<std::uint8_t>(40 * t + i));
  replay.append(e);
  Rng rng(2);
  SegmentBatch b;
  replay.sample(3, 16, rng, b);
  REQUIRE(b.observations.cols() == env.input_size());
  for (Eigen::Index row = 0; row < b.observations.rows(); ++row) {
    const int t = static_cast<int>(b.observations(row, 1));  // the step this row holds
    for (int i = 0; i < 6; ++i) CHECK(b.observations(row, 2 + i) == (1.f / 255.f) * static_cast<float>(40 * t + i));
  }
  CHECK(replay.stored_episodes().front().images == e.images);

  std::stringstream archive;
  replay.save(archive);
  ReplayBuffer restored(env, 64);
  restored.load(archive);
  CHECK(restored.stored_episodes().front().images == e.images);
  std::stringstream again;
  replay.save(again);
  ReplayBuffer without_images(small_env(), 64);
  CHECK_THROWS_AS(without_images.load(again), SerializationError);

  Episode wrong = e;
  wrong.images.pop_back();
  CHECK_THROWS_AS(replay.append(wrong), std::invalid_argument);
}
