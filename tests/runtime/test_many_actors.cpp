// Async mode with 2 and 4 actor threads (oversubscribed on 2 cores), on the point
// mass and on MuJoCo: every env step is counted once, every finished episode is in
// replay exactly once, replayed segments are valid, metrics rows are consistent and
// the learner keeps to its ratio. Stopping by signal and resuming: many_actors_stop.sh.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ho2/experiment_config.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/replay.hpp"
#include "ho2/runtime/trainer.hpp"
#include "metrics_csv.hpp"

namespace fs = std::filesystem;
using namespace ho2;

namespace {

struct Case {
  std::string config;  // file under configs/
  int actors;
  std::int64_t env_steps;
  int max_episode_steps;
};

std::string label(const Case& c) { return c.config + " with " + std::to_string(c.actors) + " actors"; }

ExperimentConfig many_actor_config(const Case& c) {
  return load_experiment(fs::path(HO2_SOURCE_DIR) / "configs" / c.config,
                         {"runner.mode=async", "runner.actors=" + std::to_string(c.actors),
                          "runner.env_steps=" + std::to_string(c.env_steps), "runner.min_replay=500",
                          "runner.learner_steps_per_env_step=0.25", "runner.replay_capacity=100000",
                          "runner.checkpoint_replay=true", "runner.checkpoint_every=1000000", "runner.log_every=250",
                          "runner.eval_every=1000000", "runner.eval_episodes=1", "runner.learner_threads=1",
                          "simulator.max_episode_steps=" + std::to_string(c.max_episode_steps),
                          // Small networks: the learner's pace, not its quality, is under test.
                          "policy.torso=[32]", "optimizer.critic_torso=[32]", "runner.batch_size=8"});
}

std::uint64_t fingerprint(const Episode& e) {
  std::uint64_t h = 1469598103934665603ull;
  for (float v : e.observations) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return h;
}

double column(const std::vector<std::string>& header, const std::vector<std::string>& row, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i < row.size() && !row[i].empty() ? std::stod(row[i]) : NAN;
  FAIL("metrics.csv has no column " << name);
  return NAN;
}

// Rows in order: env and learner steps never decrease, a row that saw steps has a
// positive rate, and the last row is at the budget.
void check_metrics(const fs::path& csv, std::int64_t budget) {
  const auto table = ho2_test::read_csv(csv);
  REQUIRE(table.size() >= 4);
  const auto& header = table.front();
  double env = 0, learner = 0;  // a row before any step has no rate to show
  for (std::size_t r = 1; r < table.size(); ++r) {
    const double e = column(header, table[r], "env_steps"), l = column(header, table[r], "learner_steps");
    CHECK(e >= env);
    CHECK(l >= learner);
    if (e > env) CHECK(column(header, table[r], "env_steps_per_s") > 0);
    if (l > learner) CHECK(column(header, table[r], "learner_steps_per_s") > 0);
    env = e;
    learner = l;
  }
  CHECK(env == static_cast<double>(budget));
}

// Segments drawn from the replay: finite, steps valid up to the episode's end and
// padding after it, a zero discount only on a valid (terminal) step.
void check_segments(const ReplayBuffer& replay) {
  SegmentBatch batch;
  Rng rng(5);
  replay.sample(8, 256, rng, batch);
  CHECK(batch.observations.allFinite());
  CHECK(batch.actions.allFinite());
  CHECK(batch.rewards.allFinite());
  for (int j = 0; j < batch.batch; ++j) {
    CHECK(batch.valid[static_cast<std::size_t>(j)] == 1.f);  // a segment starts at a stored step
    for (int t = 1; t < batch.steps; ++t) {
      const std::size_t r = static_cast<std::size_t>(t * batch.batch + j), prev = r - static_cast<std::size_t>(batch.batch);
      if (batch.valid[prev] == 0.f || batch.discounts[prev] == 0.f) CHECK(batch.valid[r] == 0.f);
    }
  }
}

void check_run(const Case& c) {
  const fs::path dir = fs::temp_directory_path() / ("ho2_test_many_actors_" + std::to_string(c.actors) + "_" + c.config);
  fs::remove_all(dir);
  const ExperimentConfig config = many_actor_config(c);
  const TrainSummary summary = train(config, dir);
  CHECK(summary.env_steps == c.env_steps);
  check_metrics(dir / "metrics.csv", c.env_steps);

  const CheckpointState end = read_checkpoint(summary.last_checkpoint);
  CHECK(end.env_steps == c.env_steps);
  Experiment experiment(config);
  ReplayBuffer replay(experiment.env(), config.runner.get_int("replay_capacity"));
  std::istringstream archive(end.replay);
  replay.load(archive);
  const std::vector<Episode> episodes = replay.stored_episodes();
  // Episodes in flight when the budget ran out are not stored: at most one per actor.
  std::int64_t stored_steps = 0;
  std::set<std::uint64_t> distinct;
  for (const Episode& e : episodes) {
    stored_steps += e.length();
    CHECK(e.length() <= c.max_episode_steps);
    distinct.insert(fingerprint(e));
  }
  CHECK(stored_steps == replay.transitions());
  CHECK(stored_steps <= c.env_steps);
  CHECK(stored_steps >= c.env_steps - static_cast<std::int64_t>(c.actors) * c.max_episode_steps);
  CHECK(static_cast<std::int64_t>(episodes.size()) == end.episodes + end.row_stats.episodes);
  CHECK(distinct.size() == episodes.size());  // no episode stored twice
  check_segments(replay);

  REQUIRE(end.learn_start >= 500);
  const double due = 0.25 * static_cast<double>(c.env_steps - end.learn_start);
  CHECK(static_cast<double>(end.learner_steps) >= 0.9 * due);
  CHECK(static_cast<double>(end.learner_steps) <= 1.1 * due);
}

}  // namespace

TEST_CASE("async with 2 and 4 actors on the point mass: steps, episodes, replay, metrics and ratio hold") {
  for (int actors : {2, 4}) {
    const Case c{"pointmass.toml", actors, 5000, 30};
    INFO(label(c));
    check_run(c);
  }
}

TEST_CASE("async with 2 and 4 actors on MuJoCo: steps, episodes, replay, metrics and ratio hold") {
  for (int actors : {2, 4}) {
    const Case c{"quickstart.toml", actors, 5000, 100};
    INFO(label(c));
    check_run(c);
  }
}
