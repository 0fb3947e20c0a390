// Learning through the whole runtime: each of MPO, RHPO and HO2 is trained from its
// config file (configs/pointmass_mpo.toml, pointmass_rhpo.toml, pointmass.toml, as
// shipped: sync mode, 12000 env steps) and must reach the success rate the configs
// state. The first evaluation (2000 env steps, a few hundred learner steps) must
// be far below it, so the rate is learned rather than given by an easy task.
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "ho2/experiment_config.hpp"
#include "ho2/runtime/trainer.hpp"
#include "metrics_csv.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kStatedSuccess = 0.8;   // eval success after 12000 env steps (the configs' header)
constexpr double kFirstEvalBelow = 0.5;  // at the first evaluation

// The eval_success_mean column of metrics.csv, rows that hold an evaluation.
std::vector<double> eval_success(const fs::path& csv) {
  const std::vector<std::vector<std::string>> table = ho2_test::read_csv(csv);
  REQUIRE(!table.empty());
  const std::vector<std::string>& header = table.front();
  const auto column = static_cast<std::size_t>(std::find(header.begin(), header.end(), "eval_success_mean") - header.begin());
  REQUIRE(column < header.size());
  std::vector<double> out;
  for (std::size_t r = 1; r < table.size(); ++r)
    if (column < table[r].size() && !table[r][column].empty()) out.push_back(std::stod(table[r][column]));
  return out;
}

void learns(const std::string& config_name) {
  const fs::path dir = fs::temp_directory_path() / ("ho2_test_learning_" + config_name);
  fs::remove_all(dir);
  const ho2::ExperimentConfig config =
      ho2::load_experiment(fs::path(HO2_SOURCE_DIR) / "configs" / (config_name + ".toml"), {});
  const ho2::TrainSummary summary = ho2::train(config, dir);
  REQUIRE(summary.last_eval.has_value());
  const std::vector<double> success = eval_success(dir / "metrics.csv");
  REQUIRE(success.size() >= 2);
  INFO(config_name << ": eval success " << success.front() << " at the first evaluation, "
                   << summary.last_eval->mean_success() << " after " << summary.env_steps << " env steps");
  CHECK(summary.env_steps == 12000);
  CHECK(success.front() < kFirstEvalBelow);
  CHECK(summary.last_eval->mean_success() >= kStatedSuccess);
  fs::remove_all(dir);
}

}  // namespace

TEST_CASE("MPO (gaussian policy) learns the point mass from configs/pointmass_mpo.toml") { learns("pointmass_mpo"); }

TEST_CASE("RHPO (mixture policy) learns the point mass from configs/pointmass_rhpo.toml") { learns("pointmass_rhpo"); }

TEST_CASE("HO2 (option policy) learns the point mass from configs/pointmass.toml") { learns("pointmass"); }
