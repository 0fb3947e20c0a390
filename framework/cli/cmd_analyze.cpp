// `ho2 analyze`: the option analysis of trained runs (HO2 paper, appendix A.1, Table 2, Figure 10).
// The work lives in framework/src/analysis; this file maps arguments onto it.
#include <iostream>

#include "commands.hpp"
#include "ho2/analysis/run_analysis.hpp"
#include "ho2/errors.hpp"

namespace ho2 {

void add_analyze_command(CLI::App& app, Action& action) {
  struct Options {
    std::vector<std::string> runs;
    int episodes = 100;
    bool compare = false;
    std::string out;
    AnalysisSettings settings;
  };
  auto opts = std::make_shared<Options>();
  AnalysisSettings& s = opts->settings;
  CLI::App* cmd = app.add_subcommand("analyze", "Option analysis of trained runs (HO2 paper, Table 2, Figure 10)");
  cmd->add_option("runs", opts->runs, "run folder(s) (newest checkpoint) or checkpoint file(s)")->required();
  cmd->add_option("--episodes", opts->episodes, "evaluation episodes per task")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_flag("--compare", opts->compare,
                "aggregate the runs into one Table 2 (mean ± std over seeds per scenario), reusing each run's "
                "analysis.json when it is of the run's newest checkpoint");
  cmd->add_option("--out", opts->out,
                  "folder for the files (default: the run folder; with --compare: print the table to stdout)");
  cmd->add_option("--perplexity", s.tsne.perplexity, "t-SNE perplexity")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--tsne-iterations", s.tsne.iterations, "t-SNE gradient steps")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--max-points", s.plot_points, "steps projected with t-SNE and plotted (uniform subsample)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--silhouette-points", s.silhouette_points, "steps the silhouette scores use (uniform subsample)")->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--task-groups", s.task_groups, "observation groups of the task space; the others are the state")->capture_default_str()
      ->delimiter(',');
  cmd->add_option("--seed", s.tsne.seed, "seed of the subsamples and the t-SNE layout")->capture_default_str();
  cmd->callback([&action, opts] {
    action = [opts] {
      if (!opts->compare && opts->runs.size() > 1 && !opts->out.empty())
        throw ConfigError({{"ho2 analyze", 0, 0, "", "--out takes one run (or add --compare)"}});
      std::vector<AnalysisReport> reports;
      for (const std::string& run : opts->runs) {
        if (opts->compare) {
          bool analysed = false;
          reports.push_back(load_or_analyze_run(run, opts->episodes, opts->settings, &analysed));
          std::cerr << run << ": " << (analysed ? "analysed " : "read analysis.json of ") << reports.back().checkpoint
                    << "\n";
        } else {
          reports.push_back(analyze_run(run, opts->episodes, opts->settings, opts->out));
          const std::filesystem::path out = opts->out.empty() ? run_folder_of(run) : std::filesystem::path(opts->out);
          std::cout << report_markdown(reports.back()) << "\nwritten: " << (out / "analysis.json").string() << ", "
                    << (out / "analysis.md").string() << ", " << (out / "analysis.svg").string() << "\n";
        }
      }
      if (opts->compare) {
        if (opts->out.empty()) {
          std::cout << comparison_markdown(compare_reports(reports));
        } else {
          write_comparison(opts->out, reports);
          const std::filesystem::path out(opts->out);
          std::cout << comparison_markdown(compare_reports(reports)) << "\nwritten: " << (out / "comparison.md").string()
                    << ", " << (out / "comparison.json").string() << ", " << (out / "comparison.svg").string() << "\n";
        }
      }
      return kOk;
    };
  });
}

}  // namespace ho2
