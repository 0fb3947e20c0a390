// `ho2 analyze` as a user runs it: on a short point-mass run it writes
// analysis.json (every field present and in range), analysis.md and analysis.svg;
// `--compare` over two seeds reuses an existing analysis.json, analyses the run
// that lacks one, and writes the Table 2 comparison.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

const fs::path kRoot = fs::temp_directory_path() / "ho2_test_analyze_command";

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& args) {
  const std::string command = std::string(HO2_CLI) + " " + args + " > " + (kRoot / "last.log").string() + " 2>&1";
  const int rc = std::system(command.c_str());
  if (rc != 0) MESSAGE(read(kRoot / "last.log"));
  return rc;
}

// A few hundred sync steps of configs/pointmass.toml (as the config smoke tests).
fs::path train_short(const std::string& name, int seed) {
  const fs::path dir = kRoot / name;
  REQUIRE(run("train " HO2_SOURCE_DIR "/configs/pointmass.toml --out " + dir.string() +
              " --set runner.mode=sync --set runner.env_steps=300 --set runner.min_replay=100"
              " --set runner.batch_size=4 --set runner.eval_every=300 --set runner.eval_episodes=1"
              " --set runner.checkpoint_every=300 --set runner.log_every=100 --set runner.learner_threads=1"
              " --set experiment.seed=" + std::to_string(seed)) == 0);
  return dir;
}

void check_score(const nlohmann::json& score) {
  if (score.is_null()) return;  // undefined: a single option was used
  CHECK(score.get<double>() >= -1.0);
  CHECK(score.get<double>() <= 1.0);
}

}  // namespace

TEST_CASE("ho2 analyze writes analysis.json, analysis.md and analysis.svg; --compare aggregates seeds") {
  fs::remove_all(kRoot);
  fs::create_directories(kRoot);
  const fs::path a = train_short("seed1", 1);
  REQUIRE(run("analyze " + a.string() + " --episodes 2 --max-points 300 --tsne-iterations 300") == 0);

  nlohmann::json j = nlohmann::json::parse(read(a / "analysis.json"));
  CHECK(j["run"].get<std::string>() == "seed1");
  CHECK(j["checkpoint"].get<std::string>() == "ckpt-000000000300.ho2ckpt");
  CHECK(j["episodes_per_task"].get<double>() == 2);
  CHECK(j["episodes"].get<double>() == 6);  // 2 per task, 3 tasks
  CHECK(j["scenario"]["body"].get<std::string>() == "pointmass");
  CHECK_FALSE(j["scenario"]["information_asymmetry"].get<bool>());
  CHECK_FALSE(j["scenario"]["limited_switches"].get<bool>());
  const int k = static_cast<int>(j["num_options"].get<double>());
  CHECK(k == 3);
  double steps = 0;
  for (const nlohmann::json& c : j["option_histogram"]) steps += c.get<double>();
  CHECK(j["option_histogram"].size() == 3);
  CHECK(steps == j["steps"].get<double>());
  CHECK(j["option_entropy"].get<double>() >= 0.0);
  CHECK(j["option_entropy"].get<double>() <= std::log(3.0) + 1e-9);
  CHECK(j["switch_rate"].get<double>() >= 0.0);
  CHECK(j["switch_rate"].get<double>() <= 1.0);
  for (const char* space : {"actions", "states", "tasks"}) {
    check_score(j["cluster_score"][space]);
    CHECK(j["spaces"][space]["points"].size() == std::min<std::size_t>(300, static_cast<std::size_t>(steps)));
  }
  CHECK(j["spaces"]["actions"]["projection"].get<std::string>() == "none");  // the point mass acts in 2-D
  CHECK(j["spaces"]["tasks"]["projection"].get<std::string>() == "t-SNE");
  CHECK(j["plot_options"].size() == j["spaces"]["states"]["points"].size());
  CHECK(read(a / "analysis.md").find("| Regular | pointmass | No IA | 1 |") != std::string::npos);
  CHECK(read(a / "analysis.svg").rfind("<svg", 0) == 0);

  // A checkpoint file is analysed the same way, its files into --out.
  const fs::path ckpt = a / "checkpoints" / "ckpt-000000000300.ho2ckpt";
  REQUIRE(run("analyze " + ckpt.string() + " --episodes 1 --max-points 50 --tsne-iterations 50 --out " +
              (kRoot / "from_file").string()) == 0);
  CHECK(nlohmann::json::parse(read(kRoot / "from_file" / "analysis.json"))["episodes"].get<double>() == 3);

  // --compare: seed1 has its analysis.json (read back), seed2 has none (analysed).
  const fs::path b = train_short("seed2", 2);
  const std::string before = read(a / "analysis.json");
  REQUIRE(run("analyze --compare " + a.string() + " " + b.string() +
              " --episodes 2 --max-points 100 --tsne-iterations 100 --out " + (kRoot / "cmp").string()) == 0);
  CHECK(read(a / "analysis.json") == before);
  CHECK(fs::exists(b / "analysis.json"));
  const std::string md = read(kRoot / "cmp" / "comparison.md");
  CHECK(md.find("| Switches | Body | IA | Seeds | Option entropy | Switch rate | Cluster score (actions) |") !=
        std::string::npos);
  CHECK(md.find("| Regular | pointmass | No IA | 2 |") != std::string::npos);
  CHECK(md.find("±") != std::string::npos);
  nlohmann::json cmp = nlohmann::json::parse(read(kRoot / "cmp" / "comparison.json"));
  REQUIRE(cmp["scenarios"].size() == 1);
  CHECK(cmp["scenarios"][0]["option_entropy"]["count"].get<double>() == 2);
  CHECK(read(kRoot / "cmp" / "comparison.svg").rfind("<svg", 0) == 0);

  // Without --out the table goes to stdout; a folder without checkpoints fails with 1.
  REQUIRE(run("analyze --compare " + a.string() + " " + b.string()) == 0);
  CHECK(read(kRoot / "last.log").find("| Regular | pointmass | No IA | 2 |") != std::string::npos);
  CHECK(std::system((std::string(HO2_CLI) + " analyze " + kRoot.string() + " > /dev/null 2>&1").c_str()) != 0);
}
