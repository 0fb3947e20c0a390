// The runtime end to end on the point mass: sync mode is bit-reproducible, a run
// resumed from a checkpoint equals the uninterrupted run, checkpoints are checked
// (learning itself: test_learning.cpp).
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ho2/ad/parameter_set.hpp"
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

const std::vector<std::string> kShort = {"runner.env_steps=2400", "runner.checkpoint_every=1000", "runner.eval_every=800",
                                         "runner.log_every=400", "runner.checkpoint_replay=true"};

}  // namespace

TEST_CASE("sync mode: two runs with one seed give identical metrics and parameters") {
  const fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b");
  const TrainSummary sa = train(config(kShort), a);
  const TrainSummary sb = train(config(kShort), b);
  CHECK(sa.env_steps == 2400);
  CHECK(sa.learner_steps > 0);
  const auto ra = learning_rows(a / "metrics.csv");
  CHECK(ra.size() >= 6);
  CHECK(ra == learning_rows(b / "metrics.csv"));
  const CheckpointState ca = read_checkpoint(sa.last_checkpoint), cb = read_checkpoint(sb.last_checkpoint);
  CHECK(ca.policy == cb.policy);
  CHECK(ca.optimizer == cb.optimizer);
  // A different seed is a different run.
  auto other = kShort;
  other.push_back("experiment.seed=99");
  const fs::path c = fresh_dir("det_c");
  train(config(other), c);
  CHECK(learning_rows(c / "metrics.csv") != ra);
}

TEST_CASE("sync mode: resuming from a checkpoint equals the uninterrupted run") {
  const fs::path full = fresh_dir("resume_full");
  const TrainSummary s = train(config(kShort), full);
  // The first periodic checkpoint, alone in a new run folder, is where we resume.
  std::vector<fs::path> checkpoints;
  for (const auto& f : fs::directory_iterator(full / "checkpoints")) checkpoints.push_back(f.path());
  std::sort(checkpoints.begin(), checkpoints.end());
  REQUIRE(checkpoints.size() >= 2);
  const fs::path resumed = fresh_dir("resume_part");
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
  CHECK(learning_rows(full / "metrics.csv") == learning_rows(resumed / "metrics.csv"));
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
