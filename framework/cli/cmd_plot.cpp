// `ho2 plot`: learning curves of many runs, seeds aggregated. The work lives in
// framework/src/runtime/run_plot.cpp; this file maps arguments onto it.
#include <iostream>

#include "commands.hpp"
#include "ho2/runtime/run_plot.hpp"

namespace ho2 {

void add_plot_command(CLI::App& app, Action& action) {
  struct Options {
    std::vector<std::string> paths;
    PlotOptions plot;
    std::string out;
    std::string title;
    std::string band = "std";
    bool table = false;
    std::vector<double> at;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("plot", "Learning curves of runs, seeds aggregated: an SVG (and PNG) or a table");
  cmd->footer(
      "Runs whose config.toml differ only in experiment.seed and experiment.output are one group, labelled with "
      "experiment.name. Each group is drawn as its mean over runs with a band. A run counts at the x values where "
      "it has the metric (rows with an empty cell are skipped) and, between them, linearly interpolated, only "
      "within its own first..last x: the mean at x is over the runs that reach x.");
  cmd->add_option("runs", opts->paths, "run folders (with metrics.csv), or folders to search for run folders below")
      ->required();
  cmd->add_option("--metric", opts->plot.metric, "metrics.csv column to plot")->capture_default_str();
  cmd->add_option("--x", opts->plot.x, "metrics.csv column of the x axis")
      ->capture_default_str()
      ->check(CLI::IsMember({"env_steps", "learner_steps", "wall_s"}));
  cmd->add_flag("--per-task", opts->plot.per_task,
                "one panel per task, all in the one SVG: for --metric <m>_mean the columns <m>_<task>");
  cmd->add_option("--band", opts->band, "band around the mean: std (± sample standard deviation) or minmax")
      ->capture_default_str()
      ->check(CLI::IsMember({"std", "minmax"}));
  cmd->add_option("--title", opts->title, "figure title (default: the metric)");
  cmd->add_option("--out", opts->out, "SVG file (default plot.svg; with --table, no SVG unless --out is given); "
                                      "a PNG is written next to it when rsvg-convert or convert is on PATH");
  auto* table = cmd->add_flag("--table", opts->table,
                              "print per group mean ± std (n=runs reaching x) as a Markdown table");
  cmd->add_option("--at", opts->at, "x values of the --table columns, comma separated (default: each group's last "
                                    "x that all its runs reach)")
      ->delimiter(',')
      ->needs(table);
  cmd->callback([&action, opts] {
    action = [opts] {
      try {
        const std::vector<std::filesystem::path> paths(opts->paths.begin(), opts->paths.end());
        const PlotData data = load_plot_data(paths, opts->plot, std::cerr);
        if (opts->table) std::cout << plot_table(data, opts->at);
        if (opts->table && opts->out.empty()) return kOk;
        const std::string svg = plot_svg(data, opts->title.empty() ? opts->plot.metric : opts->title,
                                         opts->band == "minmax" ? Band::MinMax : Band::Std);
        const auto written = write_plot(opts->out.empty() ? "plot.svg" : opts->out, svg, std::cerr);
        std::cout << "written:";
        for (std::size_t i = 0; i < written.size(); ++i) std::cout << (i ? ", " : " ") << written[i].string();
        std::cout << "\n";
        return kOk;
      } catch (const PlotError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return kUsageError;
      }
    };
  });
}

}  // namespace ho2
