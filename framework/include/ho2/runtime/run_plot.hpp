#pragma once
// `ho2 plot`: learning curves of many runs with their seeds aggregated (as
// tonic.plot draws them), and the same numbers as a Markdown table.
//
// A run folder holds metrics.csv and config.toml. Runs whose resolved configs
// differ only in experiment.seed (and experiment.output, which only says where the
// run folder went) are seeds of one experiment and form a group. A group is drawn
// as its mean over seeds with a band: ± the sample standard deviation, or min–max.
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "ho2/errors.hpp"

namespace ho2 {

// What the arguments or the runs got wrong: a missing path or column, nothing to
// plot. `ho2 plot` exits 2 on it.
class PlotError : public Error {
 public:
  using Error::Error;
};

// Every run folder the paths name: a folder with metrics.csv is a run, any other
// folder stands for every run folder below it (sorted). Each run once. Throws
// PlotError for a path that does not exist or holds no run.
std::vector<std::filesystem::path> find_runs(const std::vector<std::filesystem::path>& paths);

// One run's metric against x at the rows where both are written, x ascending.
struct Curve {
  std::string column;  // the metrics.csv column of the metric
  std::vector<double> x, y;
};

struct Run {
  std::filesystem::path dir;
  std::string name;  // experiment.name (the folder path when config.toml has none)
  std::map<std::string, std::string> config;  // config.toml flattened: "section.key" -> value as TOML text (strings bare)
  std::size_t rows = 0;                       // data rows of metrics.csv
  std::vector<Curve> curves;                  // one per plotted column, in metrics.csv's order
};

struct PlotOptions {
  std::string metric = "eval_return_mean";
  std::string x = "env_steps";
  // One panel per task, from the metric's per-task columns: metric <m>_mean plots
  // the columns <m>_<task> (eval_return_mean: eval_return_<task>).
  bool per_task = false;
};

// Reads the run's config.toml and metrics.csv and its curves of the plotted
// columns. A metrics.csv without data rows gives no curves. Throws PlotError for a
// missing config.toml or column.
Run read_run(const std::filesystem::path& dir, const PlotOptions& options);

struct RunGroup {
  std::string label;  // experiment.name, with the differing settings where names repeat
  std::vector<Run> runs;
};

// Groups in the order of their first run.
std::vector<RunGroup> group_runs(std::vector<Run> runs);

// The curve at x, linearly interpolated between its neighbouring points; none
// outside the curve's first..last x.
std::optional<double> value_at(const Curve& curve, double x);

// The curves' statistics at one x over the curves that reach it (n of them).
struct PointStats {
  double x = 0;
  std::size_t n = 0;
  double mean = 0, stddev = 0, min = 0, max = 0;  // stddev: sample (n − 1), 0 for one curve
};
PointStats stats_at(const std::vector<Curve>& curves, double x);

enum class Band { Std, MinMax };

// The band's lower and upper edge at a point: mean ± stddev, or min and max.
std::pair<double, double> band_at(const PointStats& p, Band band);

// stats_at at every x of any curve (the union of their x values).
std::vector<PointStats> aggregate(const std::vector<Curve>& curves);

// One panel: per group, its runs' curves of one column (runs without a value of it
// left out).
struct PlotPanel {
  std::string title;   // the task with --per-task, else empty
  std::string column;  // the metrics.csv column plotted
  std::vector<std::vector<Curve>> curves;
};

struct PlotData {
  std::string x_column;
  std::vector<RunGroup> groups;
  std::vector<PlotPanel> panels;
};

// Finds, reads and groups the runs the paths name. A run without data rows or
// without a row with the metric is skipped with a warning on `warnings`. Throws
// PlotError when nothing remains.
PlotData load_plot_data(const std::vector<std::filesystem::path>& paths, const PlotOptions& options,
                        std::ostream& warnings);

// The figure: one panel per PlotPanel (three to a row), the mean line and band of
// each group, the legend with each group's number of runs.
std::string plot_svg(const PlotData& data, const std::string& title, Band band);

// Per panel a Markdown table, one row per group: "mean ± std (n=seeds)" at each x
// of `at` ("n/a" where no run reaches it); with `at` empty, at the last x all of
// the group's runs reach.
std::string plot_table(const PlotData& data, const std::vector<double>& at);

// Writes the SVG and, when rsvg-convert or ImageMagick's convert is on PATH and
// succeeds, a PNG next to it. Returns the files written; a failed conversion is
// reported on `warnings`.
std::vector<std::filesystem::path> write_plot(const std::filesystem::path& svg_file, const std::string& svg,
                                              std::ostream& warnings);

}  // namespace ho2
