#include "ho2/analysis/run_analysis.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "ho2/analysis/analysis_plot.hpp"
#include "ho2/errors.hpp"
#include "ho2/runtime/atomic_file.hpp"
#include "ho2/runtime/experiment.hpp"

namespace fs = std::filesystem;

namespace ho2 {

namespace {

fs::path checkpoint_of(const fs::path& run_or_checkpoint) {
  const auto file = latest_checkpoint(run_or_checkpoint);
  if (!file) throw CheckpointError(run_or_checkpoint.string() + " is no checkpoint and holds none");
  return *file;
}

std::string scenario_title(const Scenario& s) {
  return s.body + ", " + (s.information_asymmetry ? "with IA" : "no IA") + ", " +
         (s.limited_switches ? "limited switches" : "regular");
}

}  // namespace

fs::path run_folder_of(const fs::path& run_or_checkpoint) {
  if (fs::is_directory(run_or_checkpoint)) return run_or_checkpoint;
  const fs::path folder = run_or_checkpoint.parent_path();
  return folder.filename() == "checkpoints" ? folder.parent_path() : folder;
}

AnalysisReport analyze_run(const fs::path& run_or_checkpoint, int episodes_per_task, const AnalysisSettings& settings,
                           const fs::path& out_dir) {
  const fs::path file = checkpoint_of(run_or_checkpoint);
  const fs::path run = run_folder_of(file);
  const CheckpointState checkpoint = read_checkpoint(file);
  const fs::path source = run / "config.toml";
  const Experiment experiment(load_experiment_text(checkpoint.config_toml, source));
  const ExperimentConfig& config = experiment.config();

  AnalysisReport report;
  report.run = fs::weakly_canonical(run).filename().string();
  report.checkpoint = file.filename().string();
  report.env_steps = checkpoint.env_steps;
  report.seed = config.experiment.get_int("seed");
  report.policy = config.policy.plugin;
  report.inference = config.inference.plugin;
  report.episodes_per_task = episodes_per_task;
  report.scenario = scenario_of(config, experiment.env());
  report.settings = settings;
  const OptionRollouts rollouts = record_option_rollouts(checkpoint, source, episodes_per_task);
  report.analysis = analyze_options(rollouts, experiment.env(), experiment.make_policy()->num_options(), settings);

  const fs::path out = out_dir.empty() ? run : out_dir;
  fs::create_directories(out);
  write_file_atomically(out / "analysis.json", report_json(report));
  write_file_atomically(out / "analysis.md", report_markdown(report));
  write_option_figure(out / "analysis.svg", "Option analysis: " + report.run + " (" + report.checkpoint + ")",
                      {{scenario_title(report.scenario), &report.analysis}});
  return report;
}

AnalysisReport load_or_analyze_run(const fs::path& run_or_checkpoint, int episodes_per_task,
                                   const AnalysisSettings& settings, bool* analysed) {
  const fs::path file = checkpoint_of(run_or_checkpoint);
  const fs::path stored = run_folder_of(file) / "analysis.json";
  if (fs::exists(stored)) {
    std::ifstream in(stored);
    std::stringstream text;
    text << in.rdbuf();
    AnalysisReport report;
    try {
      report = report_from_json(text.str());
    } catch (const JsonError& e) {
      throw JsonError(stored.string() + ": " + e.what());
    }
    if (report.checkpoint == file.filename().string()) {
      if (analysed) *analysed = false;
      return report;
    }
  }
  if (analysed) *analysed = true;
  return analyze_run(file, episodes_per_task, settings);
}

void write_comparison(const fs::path& out_dir, const std::vector<AnalysisReport>& reports) {
  const std::vector<ComparisonRow> rows = compare_reports(reports);
  fs::create_directories(out_dir);
  write_file_atomically(out_dir / "comparison.md", comparison_markdown(rows));
  write_file_atomically(out_dir / "comparison.json", comparison_json(rows));
  // Figure 10 shows "a median / representative model out of 5 seeds": per
  // scenario, the run whose option entropy is the median.
  std::vector<FigureRow> figure;
  for (const ComparisonRow& row : rows) {
    std::vector<const AnalysisReport*> members;
    for (std::size_t i : row.members) members.push_back(&reports[i]);
    std::sort(members.begin(), members.end(),
              [](const AnalysisReport* a, const AnalysisReport* b) { return a->analysis.entropy < b->analysis.entropy; });
    const AnalysisReport* median = members[(members.size() - 1) / 2];
    figure.push_back({scenario_title(row.scenario) + ": " + median->run, &median->analysis});
  }
  write_option_figure(out_dir / "comparison.svg", "Option analysis over " + std::to_string(reports.size()) + " runs",
                      figure);
}

}  // namespace ho2
