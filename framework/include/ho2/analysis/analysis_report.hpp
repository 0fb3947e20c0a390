#pragma once
// One run's analysis with what it was made from, as analysis.json holds it, and
// the Table 2 layout (HO2 paper, appendix A.1) that single runs and `--compare` print.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "ho2/analysis/option_analysis.hpp"
#include "ho2/experiment_config.hpp"

namespace ho2 {

// A row of Table 2: the body, information asymmetry, limited switches.
struct Scenario {
  std::string body;                    // simulator `body` setting, else the simulator's name
  bool information_asymmetry = false;  // the policy's parts see different observation groups
  bool limited_switches = false;       // the inference engine is `limited_switches`
  auto operator<=>(const Scenario&) const = default;
};

// Derived from a resolved experiment: IA holds when the policy's `*_groups` lists
// (empty = every group of `env`) are not all the same set.
Scenario scenario_of(const ExperimentConfig& config, const EnvSpec& env);

struct AnalysisReport {
  std::string run;         // run folder name
  std::string checkpoint;  // checkpoint file name
  std::int64_t env_steps = 0;
  std::int64_t seed = 0;  // the experiment's seed
  std::string policy, inference;  // plugin names
  int episodes_per_task = 0;
  Scenario scenario;
  AnalysisSettings settings;
  OptionAnalysis analysis;
};

// analysis.json or comparison.json that is not JSON or misses a field of the report.
class JsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The report as analysis.json holds it (JSON via nlohmann-json, two-space indented,
// members in a fixed order; an undefined cluster score is null).
std::string report_json(const AnalysisReport& report);
// Throws JsonError when the text is not JSON or a field is missing or has the wrong type.
AnalysisReport report_from_json(std::string_view text);

// Table 2: one row per scenario with mean ± sample standard deviation over its runs
// (seeds) of option entropy, switch rate and the three cluster scores. Undefined
// cluster scores (one option used) are left out of the mean; a cell with no defined
// value reads "n/a"; a single run shows its value without "±".
struct MetricSummary {
  int count = 0;
  double mean = 0, stddev = 0;
};
struct ComparisonRow {
  Scenario scenario;
  std::vector<std::size_t> members;  // indices of its reports
  std::vector<std::string> runs;     // their run names
  MetricSummary entropy, switch_rate, actions, states, tasks;
};
// Rows ordered as in Table 2: regular before limited switches, bodies in the order
// they first appear, no IA before IA.
std::vector<ComparisonRow> compare_reports(const std::vector<AnalysisReport>& reports);
std::string comparison_markdown(const std::vector<ComparisonRow>& rows);
// comparison.json: the rows with counts, means and standard deviations.
std::string comparison_json(const std::vector<ComparisonRow>& rows);

// analysis.md of one run: its Table 2 row and its option histogram.
std::string report_markdown(const AnalysisReport& report);

}  // namespace ho2
