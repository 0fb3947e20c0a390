// analysis.json round trips, scenarios read from experiment files, and the Table 2
// aggregation of --compare (mean and sample standard deviation over seeds).
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "ho2/analysis/analysis_report.hpp"

namespace fs = std::filesystem;
using namespace ho2;

namespace {

EnvSpec goto_env() {
  EnvSpec env;
  env.groups = {{"proprio", 0, 16}, {"targets", 16, 9}, {"task", 25, 3}};
  env.observation_size = 28;
  return env;
}

Scenario scenario(const std::string& config, const std::vector<std::string>& overrides = {}) {
  return scenario_of(load_experiment(fs::path(HO2_SOURCE_DIR) / "configs" / config, overrides), goto_env());
}

AnalysisReport report(const std::string& run, Scenario s, double entropy, std::optional<double> actions) {
  AnalysisReport r;
  r.run = run;
  r.checkpoint = "ckpt-000000000300.ho2ckpt";
  r.env_steps = 300;
  r.policy = "options";
  r.inference = s.limited_switches ? "limited_switches" : "forward";
  r.episodes_per_task = 2;
  r.scenario = std::move(s);
  OptionAnalysis& a = r.analysis;
  a.num_options = 2;
  a.steps = 4;
  a.episodes = 1;
  a.histogram = {3, 1};
  a.entropy = entropy;
  a.switch_rate = 0.25;
  a.actions = {"actions", {}, 2, actions, false, PointMatrix::Zero(2, 2)};
  a.states = {"states", {"proprio"}, 16, -0.5, true, PointMatrix::Ones(2, 2)};
  a.tasks = {"tasks", {"targets", "task"}, 12, 0.125, true, PointMatrix::Zero(2, 2)};
  a.plot_options = {0, 1};
  return r;
}

}  // namespace

TEST_CASE("scenario: body, information asymmetry from the group lists, limited switches") {
  const Scenario ia = scenario("quickstart.toml");
  CHECK(ia.body == "ball");
  CHECK(ia.information_asymmetry);
  CHECK_FALSE(ia.limited_switches);
  const Scenario no_ia = scenario("goto_ball_no_ia.toml");
  CHECK_FALSE(no_ia.information_asymmetry);
  // Lists naming every group are no asymmetry either.
  CHECK_FALSE(scenario("goto_ball_no_ia.toml", {"policy.option_groups=[\"proprio\", \"targets\", \"task\"]"})
                  .information_asymmetry);
  const Scenario ant = scenario("quickstart.toml", {"simulator.body=ant", "inference.plugin=limited_switches"});
  CHECK(ant.body == "ant");
  CHECK(ant.limited_switches);
}

TEST_CASE("analysis.json round trip keeps every field, undefined scores as null") {
  const AnalysisReport r = report("run-a", {"ball", true, false}, 0.5623, std::nullopt);
  const std::string text = report_json(r);
  CHECK(nlohmann::json::parse(text).at("cluster_score").at("actions").is_null());
  const AnalysisReport back = report_from_json(text);
  CHECK(back.run == r.run);
  CHECK(back.checkpoint == r.checkpoint);
  CHECK(back.scenario == r.scenario);
  CHECK(back.analysis.histogram == r.analysis.histogram);
  CHECK(back.analysis.entropy == doctest::Approx(r.analysis.entropy));
  CHECK_FALSE(back.analysis.actions.silhouette.has_value());
  CHECK(*back.analysis.states.silhouette == -0.5);
  CHECK(back.analysis.states.plot == r.analysis.states.plot);
  CHECK(back.analysis.tasks.groups == r.analysis.tasks.groups);
  CHECK(back.analysis.plot_options == r.analysis.plot_options);
  CHECK(back.settings.task_groups == r.settings.task_groups);
  CHECK_THROWS_AS(report_from_json("{\"run\": \"x\"}"), JsonError);  // fields missing
  CHECK_THROWS_AS(report_from_json("{\"a\": [1, 2"), JsonError);      // not JSON
  AnalysisReport big = r;  // counts stay exact
  big.env_steps = 12345678901;
  CHECK(report_from_json(report_json(big)).env_steps == 12345678901);
}

TEST_CASE("compare: one row per scenario in Table 2 order, mean and sample std over seeds") {
  const Scenario ball_ia{"ball", true, false}, ball{"ball", false, false}, ant_ls{"ant", false, true};
  const std::vector<AnalysisReport> reports = {report("a", ball_ia, 1.0, 0.1), report("b", ant_ls, 2.0, 0.2),
                                               report("c", ball_ia, 2.0, std::nullopt), report("d", ball, 1.5, 0.3),
                                               report("e", ball_ia, 3.0, 0.3)};
  const auto rows = compare_reports(reports);
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].scenario == ball);  // regular, ball, no IA
  CHECK(rows[1].scenario == ball_ia);
  CHECK(rows[2].scenario == ant_ls);  // limited switches last
  // Entropies 1, 2, 3: mean 2, sample std 1. Action scores 0.1 and 0.3 (one undefined).
  CHECK(rows[1].runs == std::vector<std::string>{"a", "c", "e"});
  CHECK(rows[1].entropy.mean == doctest::Approx(2.0));
  CHECK(rows[1].entropy.stddev == doctest::Approx(1.0));
  CHECK(rows[1].actions.count == 2);
  CHECK(rows[1].actions.mean == doctest::Approx(0.2));
  CHECK(rows[1].actions.stddev == doctest::Approx(std::sqrt(0.02)));
  const std::string md = comparison_markdown(rows);
  CHECK(md.find("| Regular | ball | With IA | 3 | 2.000 ± 1.000 | 0.250 ± 0.000 | 0.200 ± 0.141 |") != std::string::npos);
  CHECK(md.find("| Limited Switches | ant | No IA | 1 | 2.000 | 0.250 | 0.200 | -0.500 | 0.125 |") != std::string::npos);
  CHECK(nlohmann::json::parse(comparison_json(rows)).at("scenarios").size() == 3);
  CHECK(report_markdown(reports[2]).find("| n/a |") != std::string::npos);
}
