// The runtime end to end on the point mass: sync mode is bit-reproducible, a run
// resumed from a checkpoint equals the uninterrupted run, checkpoints are checked,
// metrics.csv has the runtime's columns plus the optimizer's declared ones (learning
// itself: test_learning.cpp).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ho2/ad/parameter_set.hpp"
#include "ho2/errors.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/trainer.hpp"
#include "metrics_csv.hpp"

namespace fs = std::filesystem;
using namespace ho2;

namespace {

ExperimentConfig config(const std::vector<std::string>& overrides) {
  return load_experiment(fs::path(HO2_SOURCE_DIR) / "configs" / "pointmass.toml", overrides);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ho2_test_training_" + name);
  fs::remove_all(dir);
  return dir;
}

// metrics.csv without the wall-clock columns (the only ones allowed to differ).
std::vector<std::vector<std::string>> learning_rows(const fs::path& csv) {
  const std::vector<std::vector<std::string>> table = ho2_test::read_csv(csv);
  std::vector<std::vector<std::string>> rows;
  if (table.empty()) return rows;
  const std::vector<std::string>& header = table.front();
  for (std::size_t r = 1; r < table.size(); ++r) {
    std::vector<std::string> kept;
    for (std::size_t i = 0; i < table[r].size(); ++i)
      if (header[i] != "wall_s" && header[i].find("_per_s") == std::string::npos) kept.push_back(table[r][i]);
    rows.push_back(kept);
  }
  return rows;
}

std::vector<std::string> with(std::vector<std::string> base, const std::vector<std::string>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

const std::vector<std::string> kShort = {"runner.env_steps=2400", "runner.checkpoint_every=1000", "runner.eval_every=800",
                                         "runner.log_every=400", "runner.checkpoint_replay=true"};

}  // namespace

namespace {

// Two sync runs with one seed (and `extra` settings) give identical metrics and
// parameters; another seed gives another run.
void check_deterministic(const std::vector<std::string>& extra, const std::string& name) {
  const std::vector<std::string> settings = with(kShort, extra);
  const fs::path a = fresh_dir(name + "_det_a"), b = fresh_dir(name + "_det_b");
  const TrainSummary sa = train(config(settings), a);
  const TrainSummary sb = train(config(settings), b);
  CHECK(sa.env_steps == 2400);
  CHECK(sa.learner_steps > 0);
  const auto ra = learning_rows(a / "metrics.csv");
  CHECK(ra.size() >= 6);
  CHECK(ra == learning_rows(b / "metrics.csv"));
  const CheckpointState ca = read_checkpoint(sa.last_checkpoint), cb = read_checkpoint(sb.last_checkpoint);
  CHECK(ca.policy == cb.policy);
  CHECK(ca.optimizer == cb.optimizer);
  CHECK(ca.observation_moments == cb.observation_moments);
  const fs::path c = fresh_dir(name + "_det_c");
  train(config(with(settings, {"experiment.seed=99"})), c);
  CHECK(learning_rows(c / "metrics.csv") != ra);
}

// A sync run resumed from its first periodic checkpoint equals the uninterrupted run.
void check_resume_equals_uninterrupted(const std::vector<std::string>& extra, const std::string& name) {
  const fs::path full = fresh_dir(name + "_resume_full");
  const TrainSummary s = train(config(with(kShort, extra)), full);
  // The first periodic checkpoint, alone in a new run folder, is where we resume.
  std::vector<fs::path> checkpoints;
  for (const auto& f : fs::directory_iterator(full / "checkpoints")) checkpoints.push_back(f.path());
  std::sort(checkpoints.begin(), checkpoints.end());
  REQUIRE(checkpoints.size() >= 2);
  const fs::path resumed = fresh_dir(name + "_resume_part");
  fs::create_directories(resumed / "checkpoints");
  fs::copy(checkpoints.front(), resumed / "checkpoints");
  const CheckpointState mid = read_checkpoint(checkpoints.front());
  CHECK(mid.env_steps >= 1000);
  CHECK(mid.env_steps < 2400);
  // The metrics rows written up to the checkpoint belong to the resumed run too.
  fs::copy(full / "metrics.csv", resumed / "metrics.csv");
  const ExperimentConfig cfg = load_experiment_text(mid.config_toml, resumed / "config.toml");
  const TrainSummary r = train(cfg, resumed, mid);
  CHECK(r.env_steps == s.env_steps);
  CHECK(r.learner_steps == s.learner_steps);
  const CheckpointState end_full = read_checkpoint(s.last_checkpoint), end_resumed = read_checkpoint(r.last_checkpoint);
  CHECK(end_full.policy == end_resumed.policy);
  CHECK(end_full.target_policy == end_resumed.target_policy);
  CHECK(end_full.optimizer == end_resumed.optimizer);
  CHECK(end_full.observation_moments == end_resumed.observation_moments);
  CHECK(end_full.policy_observation_moments == end_resumed.policy_observation_moments);
  CHECK(learning_rows(full / "metrics.csv") == learning_rows(resumed / "metrics.csv"));
}

const std::vector<std::string> kNormalized = {"runner.normalize_observations=true"};

}  // namespace

TEST_CASE("sync mode: two runs with one seed give identical metrics and parameters") {
  check_deterministic({}, "raw");
}

TEST_CASE("sync mode with normalize_observations: two runs with one seed are identical") {
  check_deterministic(kNormalized, "normalized");
}

TEST_CASE("sync mode: resuming from a checkpoint equals the uninterrupted run") {
  check_resume_equals_uninterrupted({}, "raw");
}

TEST_CASE("sync mode with normalize_observations: resuming equals the uninterrupted run") {
  check_resume_equals_uninterrupted(kNormalized, "normalized");
}

namespace {

// Trains a sync run whose checkpoints hold no replay and resumes it from the first
// one in `mode`, into a folder of its own.
TrainSummary resume_without_replay(const std::string& mode, CheckpointState& mid) {
  const fs::path full = fs::temp_directory_path() / "ho2_test_training_noreplay_full";
  if (!fs::exists(full / "checkpoints"))
    train(config({"runner.env_steps=2400", "runner.checkpoint_every=1000", "runner.eval_every=2400"}), full);
  std::vector<fs::path> checkpoints;
  for (const auto& f : fs::directory_iterator(full / "checkpoints")) checkpoints.push_back(f.path());
  std::sort(checkpoints.begin(), checkpoints.end());
  REQUIRE(checkpoints.size() >= 2);
  mid = read_checkpoint(checkpoints.front());
  REQUIRE(mid.replay.empty());
  const fs::path resumed = fresh_dir("noreplay_" + mode);
  fs::create_directories(resumed / "checkpoints");
  fs::copy(checkpoints.front(), resumed / "checkpoints");
  return train(load_experiment_text(mid.config_toml, resumed / "config.toml", {"runner.mode=" + mode}), resumed, mid);
}

}  // namespace

TEST_CASE("a run resumed without its replay keeps to the learner ratio once the replay is refilled") {
  // pointmass.toml: 0.25 learner steps per env step, min_replay 500, episodes of 30
  // steps. The resumed run refills 500 to 530 transitions (they arrive per episode),
  // then learns 0.25 per env step on top of the steps it had: it neither waits until
  // the ratio has earned those again nor lets the actors run on without learning.
  fresh_dir("noreplay_full");
  CheckpointState mid;
  const auto due = [&](int refill) { return mid.learner_steps + (2400 - (mid.env_steps + refill)) / 4; };
  const TrainSummary sync = resume_without_replay("sync", mid);
  REQUIRE(mid.learner_steps >= 100);
  CHECK(sync.env_steps == 2400);
  CHECK(sync.learner_steps <= due(500));
  CHECK(sync.learner_steps >= due(530));
  // Async: the actors run at most 100 learner steps (kSlack) ahead of the learner.
  const TrainSummary async = resume_without_replay("async", mid);
  CHECK(async.env_steps == 2400);
  CHECK(async.learner_steps <= due(500));
  CHECK(async.learner_steps >= due(530) - 101);
}

TEST_CASE("a checkpoint written before the first learner step resumes") {
  // min_replay 1000 with checkpoints every 300 env steps: the first two checkpoints
  // hold an optimizer that has not stepped yet.
  const fs::path dir = fresh_dir("before_learning");
  const TrainSummary first = train(config({"runner.env_steps=600", "runner.checkpoint_every=300", "runner.min_replay=1000",
                                           "runner.eval_every=600", "runner.checkpoint_replay=true"}),
                                   dir);
  REQUIRE(first.learner_steps == 0);
  const CheckpointState state = read_checkpoint(first.last_checkpoint);
  const TrainSummary resumed =
      train(load_experiment_text(state.config_toml, dir / "config.toml", {"runner.env_steps=1500"}), dir, state);
  CHECK(resumed.env_steps == 1500);
  CHECK(resumed.learner_steps > 0);
}

TEST_CASE("a corrupt or truncated checkpoint is rejected whole") {
  const fs::path dir = fresh_dir("corrupt");
  const TrainSummary s = train(config({"runner.env_steps=600", "runner.eval_every=600"}), dir);
  std::ifstream in(s.last_checkpoint, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const fs::path bad = dir / "bad.ho2ckpt";
  std::ofstream(bad, std::ios::binary) << bytes.substr(0, bytes.size() - 100);
  CHECK_THROWS_AS(read_checkpoint(bad), CheckpointError);
  bytes[bytes.size() / 2] ^= 0x5a;
  std::ofstream(bad, std::ios::binary | std::ios::trunc) << bytes;
  CHECK_THROWS_WITH_AS(read_checkpoint(bad), doctest::Contains("checksum"), CheckpointError);
  std::ofstream(bad, std::ios::binary | std::ios::trunc) << "not a checkpoint at all";
  CHECK_THROWS_AS(read_checkpoint(bad), CheckpointError);
  // A checkpoint of another architecture does not fit.
  CheckpointState good = read_checkpoint(s.last_checkpoint);
  const ExperimentConfig other = config({"policy.torso=[8]"});
  CHECK_THROWS_AS(train(other, fresh_dir("mismatch"), good), CheckpointError);
}

TEST_CASE("the run folder has the resolved config, metrics, plot and checkpoints") {
  const fs::path dir = fresh_dir("folder");
  const TrainSummary s = train(config({"runner.env_steps=800", "runner.eval_every=400"}), dir);
  CHECK(fs::exists(dir / "config.toml"));
  CHECK(fs::exists(dir / "metrics.csv"));
  CHECK(fs::exists(dir / "learning_curves.svg"));
  CHECK(fs::exists(s.last_checkpoint));
  // The resolved config validates again and fills every default.
  const ExperimentConfig again = load_experiment(dir / "config.toml");
  CHECK(again.runner.get_int("env_steps") == 800);
  CHECK(again.policy.settings.get_int("num_options") == 3);
  std::ifstream csv(dir / "metrics.csv");
  std::string header;
  std::getline(csv, header);
  for (const char* col : {"env_steps", "learner_steps", "wall_s", "eval_return_mean", "eval_success_mean",
                          "eval_return_target_0", "critic_loss", "kl_mean", "temperature", "option_entropy",
                          "switch_rate", "blowups"})
    CHECK_MESSAGE(header.find(col) != std::string::npos, col);
}

namespace {

// The point mass trained by another optimizer: `optimizer` is the whole [optimizer]
// section, `plugin_dir` an extra plugin folder (or "").
ExperimentConfig short_run(const std::string& optimizer, const std::string& plugin_dir = "") {
  std::string toml = R"(
[experiment]
name = "pointmass-optimizer-metrics"
seed = 3

[simulator]
plugin = "pointmass"
control_dt = 0.4
max_episode_steps = 30

[policy]
plugin = "options"
torso = [32]
num_options = 3

[inference]
plugin = "forward"

[runner]
mode = "sync"
env_steps = 1200
min_replay = 200
batch_size = 16
segment_length = 4
learner_steps_per_env_step = 0.5
eval_every = 600
eval_episodes = 2
log_every = 200
checkpoint_every = 1200
learner_threads = 1
)";
  toml += optimizer;
  if (!plugin_dir.empty()) toml += "\n[plugins]\npaths = [\"" + plugin_dir + "\"]\n";
  return load_experiment_text(toml, fs::path(HO2_SOURCE_DIR) / "configs" / "optimizer_metrics_test.toml");
}

}  // namespace

TEST_CASE("metrics.csv has the runtime's columns plus exactly the optimizer's declared ones") {
  const fs::path dir = fresh_dir("template_optimizer");
  const TrainSummary s = train(short_run("[optimizer]\nplugin = \"template_optimizer\"\ntemperature = 0.5\n"), dir);
  CHECK(s.env_steps == 1200);
  REQUIRE(s.learner_steps > 100);
  const std::vector<std::vector<std::string>> table = ho2_test::read_csv(dir / "metrics.csv");
  REQUIRE(table.size() >= 6);
  const std::vector<std::string> runtime = {
      "env_steps",          "learner_steps",        "wall_s",           "env_steps_per_s",
      "learner_steps_per_s", "episodes",            "train_return_mean", "train_success_mean",
      "switch_rate",        "blowups",              "replay_transitions", "eval_return_mean",
      "eval_success_mean",  "eval_return_target_0", "eval_success_target_0", "eval_return_target_1",
      "eval_success_target_1", "eval_return_target_2", "eval_success_target_2"};
  // The template's own metrics in its declared order, none of MPO's.
  std::vector<std::string> expected = runtime;
  for (const char* m : {"weighted_nll", "weight_ess", "grad_norm"}) expected.push_back(m);
  CHECK(table.front() == expected);

  // Every row after learning started has every metric, finite; each changes over
  // the run; the ESS lies in [1, valid rows of a batch].
  const std::size_t first = runtime.size();
  std::vector<std::set<std::string>> seen(3);
  int learning_rows = 0;
  double learner_steps = 0;
  for (std::size_t r = 1; r < table.size(); ++r) {
    const std::vector<std::string>& row = table[r];
    if (std::stod(row[1]) == learner_steps) continue;  // no learner step since the previous row
    learner_steps = std::stod(row[1]);
    ++learning_rows;
    REQUIRE(row.size() == expected.size());
    for (std::size_t i = 0; i < 3; ++i) {
      INFO("row " << r << " " << expected[first + i] << " = '" << row[first + i] << "'");
      REQUIRE(!row[first + i].empty());
      CHECK(std::isfinite(std::stod(row[first + i])));
      seen[i].insert(row[first + i]);
    }
    const double ess = std::stod(row[first + 1]);
    CHECK(ess >= 1.0);
    CHECK(ess <= 4.0 * 16.0);
  }
  CHECK(learning_rows >= 4);
  for (std::size_t i = 0; i < 3; ++i) CHECK_MESSAGE(seen[i].size() >= 3, expected[first + i]);
  // Fitting the weighted replayed behaviour: the loss of the last row is below the first's.
  double first_nll = 0, last_nll = 0;
  bool any = false;
  for (std::size_t r = 1; r < table.size(); ++r)
    if (!table[r][first].empty()) {
      if (!any) first_nll = std::stod(table[r][first]);
      last_nll = std::stod(table[r][first]);
      any = true;
    }
  INFO("weighted_nll: first row " << first_nll << ", last row " << last_nll);
  CHECK(last_nll < first_nll);
}

TEST_CASE("an optimizer metric named like a runtime column stops the run before it writes anything") {
  const fs::path dir = fresh_dir("clashing_optimizer");
  const ExperimentConfig cfg = short_run("[optimizer]\nplugin = \"clashing_optimizer\"\n", HO2_TEST_PLUGIN_DIR);
  std::string message;
  try {
    train(cfg, dir);
  } catch (const PluginError& e) {
    message = e.what();
  }
  INFO(message);
  CHECK(message.find("optimizer plugin 'clashing_optimizer'") != std::string::npos);
  CHECK(message.find("'eval_return_mean'") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "metrics.csv"));
}
