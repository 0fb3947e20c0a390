// `ho2 plot`'s machinery: run folders found and read, seeds grouped, curves
// aggregated over seeds, drawn as SVG and tabulated as Markdown.
#include "ho2/runtime/run_plot.hpp"

#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include "ho2/runtime/atomic_file.hpp"
#include "ho2/runtime/metrics_log.hpp"
#include "ho2/runtime/svg.hpp"
#include "ho2/text.hpp"

namespace ho2 {
namespace fs = std::filesystem;

namespace {

using FlatConfig = std::map<std::string, std::string>;

// The settings that differ between the runs of one experiment: experiment.seed, and the
// folder the run folder went into.
constexpr const char* kSeedOnlyKeys[] = {"experiment.seed", "experiment.output"};

bool is_run(const fs::path& dir) { return fs::is_regular_file(dir / "metrics.csv"); }

// ---- reading runs ----

toml::table parse_config(const fs::path& dir) {
  const fs::path file = dir / "config.toml";
  if (!fs::is_regular_file(file))
    throw PlotError("run " + dir.string() + ": no config.toml (its settings tell which runs are seeds of one experiment)");
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw PlotError(file.string() + ":" + std::to_string(e.source().begin.line) + ": TOML syntax error: " +
                    std::string(e.description()));
  }
}

void flatten(const toml::table& table, const std::string& prefix, FlatConfig& out) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix + std::string(key.str());
    if (const toml::table* sub = node.as_table()) {
      flatten(*sub, path + ".", out);
    } else if (const auto* string = node.as_string()) {
      out[path] = string->get();  // bare, as labels show it
    } else {
      std::ostringstream text;
      node.visit([&text](const auto& value) { text << value; });
      out[path] = text.str();
    }
  }
}

void require_column(const fs::path& dir, const MetricsTable& table, const std::string& column) {
  if (!table.find(column))
    throw PlotError("run " + dir.string() + ": metrics.csv has no column " + column + did_you_mean(column, table.columns));
}

// The per-task columns of metric "<m>_mean" are "<m>_<task>": this returns "<m>_".
std::string per_task_prefix(const std::string& metric) {
  const std::string mean = "mean";
  if (!metric.ends_with("_" + mean))
    throw PlotError("--per-task needs a metric <m>_mean with per-task columns <m>_<task> (eval_return_mean, "
                    "eval_success_mean), not " + metric);
  return metric.substr(0, metric.size() - mean.size());
}

std::vector<std::string> plotted_columns(const fs::path& dir, const MetricsTable& table, const PlotOptions& options) {
  if (!options.per_task) {
    require_column(dir, table, options.metric);
    return {options.metric};
  }
  const std::string prefix = per_task_prefix(options.metric);
  std::vector<std::string> columns;
  for (const std::string& c : table.columns)
    if (c.starts_with(prefix) && c != options.metric) columns.push_back(c);
  if (columns.empty()) throw PlotError("run " + dir.string() + ": metrics.csv has no per-task column " + prefix + "<task>");
  return columns;
}

Curve curve_of(const MetricsTable& table, std::size_t x, const std::string& column) {
  const std::size_t y = *table.find(column);
  std::vector<std::pair<double, double>> points;
  for (const std::vector<double>& row : table.rows)
    if (!std::isnan(row[x]) && !std::isnan(row[y])) points.emplace_back(row[x], row[y]);
  // value_at searches x; the rows of a run are in step order already, this makes sure.
  std::stable_sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Curve curve{column, {}, {}};
  for (const auto& [px, py] : points) {
    curve.x.push_back(px);
    curve.y.push_back(py);
  }
  return curve;
}

bool has_points(const Run& run) {
  return std::any_of(run.curves.begin(), run.curves.end(), [](const Curve& c) { return !c.x.empty(); });
}

// ---- grouping ----

FlatConfig group_key(const Run& run) {
  FlatConfig key = run.config;
  for (const char* k : kSeedOnlyKeys) key.erase(k);
  return key;
}

std::optional<std::string> setting(const FlatConfig& config, const std::string& key) {
  const auto it = config.find(key);
  if (it == config.end()) return std::nullopt;
  return it->second;
}

// The keys on which some of `configs` differ (a key one lacks included).
std::vector<std::string> differing_keys(const std::vector<const FlatConfig*>& configs) {
  std::set<std::string> all;
  for (const FlatConfig* c : configs)
    for (const auto& kv : *c) all.insert(kv.first);
  std::vector<std::string> keys;
  for (const std::string& k : all) {
    const auto first = setting(*configs.front(), k);
    if (std::any_of(configs.begin(), configs.end(), [&](const FlatConfig* c) { return setting(*c, k) != first; }))
      keys.push_back(k);
  }
  return keys;
}

// experiment.name, and where groups share it the settings that tell them apart
// when at most three do (so every label is distinct), else "#1", "#2", ...
void label_groups(std::vector<RunGroup>& groups, const std::vector<FlatConfig>& keys) {
  constexpr std::size_t kMaxShown = 3;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const std::string& name = groups[i].runs.front().name;
    std::vector<const FlatConfig*> same;
    std::size_t index = 0;  // i's place among the groups of its name
    for (std::size_t j = 0; j < groups.size(); ++j) {
      if (groups[j].runs.front().name != name) continue;
      if (j == i) index = same.size();
      same.push_back(&keys[j]);
    }
    groups[i].label = name;
    if (same.size() == 1) continue;
    const std::vector<std::string> differ = differing_keys(same);
    if (differ.size() > kMaxShown) {
      groups[i].label += " #" + std::to_string(index + 1);
      continue;
    }
    std::string parts;
    for (const std::string& k : differ)
      parts += (parts.empty() ? "" : ", ") + k + "=" + setting(keys[i], k).value_or("(unset)");
    groups[i].label += " (" + parts + ")";
  }
}

// ---- panels ----

std::vector<PlotPanel> make_panels(const std::vector<RunGroup>& groups, const PlotOptions& options) {
  // The columns with a value anywhere, in the order the runs first have them.
  std::vector<std::string> columns;
  for (const RunGroup& g : groups)
    for (const Run& run : g.runs)
      for (const Curve& c : run.curves)
        if (!c.x.empty() && std::find(columns.begin(), columns.end(), c.column) == columns.end())
          columns.push_back(c.column);
  const std::size_t prefix = options.per_task ? per_task_prefix(options.metric).size() : 0;
  std::vector<PlotPanel> panels;
  for (const std::string& column : columns) {
    PlotPanel& panel = panels.emplace_back();
    panel.title = options.per_task ? column.substr(prefix) : "";
    panel.column = column;
    for (const RunGroup& g : groups) {
      std::vector<Curve>& curves = panel.curves.emplace_back();
      for (const Run& run : g.runs)
        for (const Curve& c : run.curves)
          if (c.column == column && !c.x.empty()) curves.push_back(c);
    }
  }
  return panels;
}

// ---- numbers ----

// `value` with `decimals` decimals; a value that rounds to zero prints without sign.
std::string fixed(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double rounded = std::round(value * scale) / scale;
  if (rounded == 0) rounded = 0;  // -0 becomes 0
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, rounded);
  return buf;
}

// An x value as a column heading: integers in full (1000000, not 1e+06).
std::string x_text(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// "mean ± stddev (n=seeds)": three significant digits of the larger of the two,
// both to the same decimals.
std::string stats_cell(const PointStats& s) {
  if (s.n == 0) return "n/a";
  const double largest = std::max(std::abs(s.mean), s.stddev);
  const int decimals = largest > 0 ? std::clamp(2 - static_cast<int>(std::floor(std::log10(largest))), 0, 6) : 0;
  return fixed(s.mean, decimals) + " ± " + fixed(s.stddev, decimals) + " (n=" + std::to_string(s.n) + ")";
}

// The last x that every curve reaches; none without curves.
std::optional<double> last_common_x(const std::vector<Curve>& curves) {
  if (curves.empty()) return std::nullopt;
  double x = std::numeric_limits<double>::infinity();
  for (const Curve& c : curves) x = std::min(x, c.x.back());
  return x;
}

std::string panel_table(const PlotData& data, const PlotPanel& panel, const std::vector<double>& at) {
  std::ostringstream md;
  std::string rule = "|---|";
  md << "| group |";
  if (at.empty()) {
    md << " " << data.x_column << " | " << panel.column << " |";
    rule += "---|---|";
  }
  for (double x : at) {
    md << " " << data.x_column << "=" << x_text(x) << " |";
    rule += "---|";
  }
  md << "\n" << rule << "\n";
  for (std::size_t g = 0; g < data.groups.size(); ++g) {
    const std::vector<Curve>& curves = panel.curves[g];
    md << "| " << data.groups[g].label << " |";
    if (at.empty()) {
      const auto x = last_common_x(curves);
      md << " " << (x ? x_text(*x) : "n/a") << " | " << (x ? stats_cell(stats_at(curves, *x)) : "n/a") << " |";
    }
    for (double x : at) md << " " << stats_cell(stats_at(curves, x)) << " |";
    md << "\n";
  }
  return md.str();
}

// ---- SVG ----

// One panel: its axes and plot area (the area's offsets inside the panel).
constexpr double kPanelWidth = 440, kPanelHeight = 300;
constexpr double kAreaLeft = 72, kAreaRight = 16, kAreaTop = 28, kAreaBottom = 44;
constexpr double kTitleHeight = 34, kLegendRow = 18;
constexpr std::size_t kPanelsPerRow = 3;

struct Range {
  double lo, hi;
};

// x from 0 (or the first x below it) to the last x; y over the bands, padded by 5 %.
std::pair<Range, Range> panel_ranges(const std::vector<std::vector<PointStats>>& stats, Band band) {
  Range x{0, 0};
  Range y{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& series : stats)
    for (const PointStats& p : series) {
      x = {std::min(x.lo, p.x), std::max(x.hi, p.x)};
      const auto [lo, hi] = band_at(p, band);
      y = {std::min(y.lo, lo), std::max(y.hi, hi)};
    }
  if (x.hi <= x.lo) x.hi = x.lo + 1;
  if (!(y.hi > y.lo)) y = {y.lo - 0.5, y.lo + 0.5};  // flat curves (y.lo is finite: a panel has points)
  const double pad = 0.05 * (y.hi - y.lo);
  return {x, {y.lo - pad, y.hi + pad}};
}

// The ticks of an axis: integer multiples of a nice step, so the one at zero is 0
// exactly. Labels share one unit (k, M or G from 10^4, 10^6, 10^9) and as many
// decimals as the step needs; zero reads "0".
struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};
Ticks axis_ticks(Range range) {
  const double step = nice_step(range.hi - range.lo, 5);
  const double largest = std::max(std::abs(range.lo), std::abs(range.hi));
  struct Unit {
    double from, scale;
    const char* suffix;
  };
  constexpr Unit kUnits[] = {{1e9, 1e9, "G"}, {1e6, 1e6, "M"}, {1e4, 1e3, "k"}, {0, 1, ""}};
  const Unit unit = *std::find_if(std::begin(kUnits), std::end(kUnits), [&](const Unit& u) { return largest >= u.from; });
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step / unit.scale) + 1e-9)));
  Ticks t;
  for (auto i = static_cast<long long>(std::ceil(range.lo / step - 1e-9)); static_cast<double>(i) * step <= range.hi; ++i) {
    const double v = static_cast<double>(i) * step;
    t.values.push_back(v);
    t.labels.push_back(i == 0 ? "0" : fixed(v / unit.scale, decimals) + unit.suffix);
  }
  return t;
}

void draw_panel(std::ostream& svg, double ox, double oy, const PlotPanel& panel, const std::string& x_label, Band band) {
  std::vector<std::vector<PointStats>> stats;
  for (const auto& curves : panel.curves) stats.push_back(aggregate(curves));
  // Not a structured binding: Clang before 16 cannot capture one in the lambdas below.
  const std::pair<Range, Range> ranges = panel_ranges(stats, band);
  const Range &xr = ranges.first, &yr = ranges.second;
  const double left = ox + kAreaLeft, top = oy + kAreaTop;
  const double w = kPanelWidth - kAreaLeft - kAreaRight, h = kPanelHeight - kAreaTop - kAreaBottom;
  auto X = [&](double x) { return left + w * (x - xr.lo) / (xr.hi - xr.lo); };
  auto Y = [&](double y) { return top + h * (1 - (y - yr.lo) / (yr.hi - yr.lo)); };

  if (!panel.title.empty())
    svg << "<text x='" << left + w / 2 << "' y='" << top - 8 << "' text-anchor='middle' font-size='13'>"
        << svg_escape(panel.title) << "</text>\n";
  const Ticks yt = axis_ticks(yr), xt = axis_ticks(xr);
  for (std::size_t i = 0; i < yt.values.size(); ++i)
    svg << "<line x1='" << left << "' x2='" << left + w << "' y1='" << Y(yt.values[i]) << "' y2='" << Y(yt.values[i])
        << "' stroke='#ddd'/><text x='" << left - 6 << "' y='" << Y(yt.values[i]) + 4 << "' text-anchor='end'>"
        << yt.labels[i] << "</text>\n";
  for (std::size_t i = 0; i < xt.values.size(); ++i)
    svg << "<line x1='" << X(xt.values[i]) << "' x2='" << X(xt.values[i]) << "' y1='" << top << "' y2='" << top + h
        << "' stroke='#eee'/><text x='" << X(xt.values[i]) << "' y='" << top + h + 16 << "' text-anchor='middle'>"
        << xt.labels[i] << "</text>\n";
  svg << "<rect x='" << left << "' y='" << top << "' width='" << w << "' height='" << h
      << "' fill='none' stroke='#333'/>\n"
      << "<text x='" << left + w / 2 << "' y='" << oy + kPanelHeight - 8 << "' text-anchor='middle'>"
      << svg_escape(x_label) << "</text>\n"
      << "<text transform='translate(" << ox + 16 << "," << top + h / 2 << ") rotate(-90)' text-anchor='middle'>"
      << svg_escape(panel.column) << "</text>\n";
  // Bands under every line.
  for (std::size_t g = 0; g < stats.size(); ++g) {
    if (stats[g].size() < 2) continue;
    svg << "<polygon fill='" << plot_colour(g) << "' fill-opacity='0.2' stroke='none' points='";
    for (const PointStats& p : stats[g]) svg << X(p.x) << "," << Y(band_at(p, band).second) << " ";
    for (auto p = stats[g].rbegin(); p != stats[g].rend(); ++p) svg << X(p->x) << "," << Y(band_at(*p, band).first) << " ";
    svg << "'/>\n";
  }
  for (std::size_t g = 0; g < stats.size(); ++g) {
    if (stats[g].size() == 1)  // a single point makes no line
      svg << "<circle cx='" << X(stats[g][0].x) << "' cy='" << Y(stats[g][0].mean) << "' r='3' fill='" << plot_colour(g)
          << "'/>\n";
    if (stats[g].size() < 2) continue;
    svg << "<polyline fill='none' stroke='" << plot_colour(g) << "' stroke-width='2' points='";
    for (const PointStats& p : stats[g]) svg << X(p.x) << "," << Y(p.mean) << " ";
    svg << "'/>\n";
  }
}

// ---- PNG ----

std::optional<fs::path> on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path file = fs::path(dir.empty() ? "." : dir) / program;
    if (fs::is_regular_file(file) && ::access(file.c_str(), X_OK) == 0) return file;
  }
  return std::nullopt;
}

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// A PNG of the SVG from the first rasteriser on PATH that succeeds: rsvg-convert
// (librsvg2-bin), else ImageMagick's convert. Their exit status is checked: a
// convert that cannot read SVG must not leave a file that passes for the plot.
std::optional<fs::path> rasterise(const fs::path& svg, std::ostream& warnings) {
  fs::path png = svg;
  png.replace_extension(".png");
  if (png == svg) return std::nullopt;
  const std::pair<const char*, std::string> tools[] = {
      {"rsvg-convert", "-o " + shell_quoted(png.string()) + " " + shell_quoted(svg.string())},
      {"convert", shell_quoted(svg.string()) + " " + shell_quoted(png.string())}};
  for (const auto& [tool, args] : tools) {
    const auto program = on_path(tool);
    if (!program) continue;
    fs::remove(png);  // an older plot's PNG must not stay next to this SVG
    const int status = std::system((shell_quoted(program->string()) + " " + args + " > /dev/null 2>&1").c_str());
    if (status == 0 && fs::is_regular_file(png) && fs::file_size(png) > 0) return png;
    fs::remove(png);
    warnings << "warning: " << tool << " made no PNG (exit status "
             << (status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1) << ")\n";
  }
  return std::nullopt;
}

}  // namespace

std::vector<fs::path> find_runs(const std::vector<fs::path>& paths) {
  std::vector<fs::path> runs;
  std::set<fs::path> seen;  // canonical paths: a run named twice is read once
  auto add = [&](const fs::path& dir) {
    if (seen.insert(fs::weakly_canonical(dir)).second) runs.push_back(dir);
  };
  for (const fs::path& path : paths) {
    if (!fs::exists(path)) throw PlotError(path.string() + ": no such file or folder");
    if (is_run(path)) {
      add(path);
      continue;
    }
    if (!fs::is_directory(path))
      throw PlotError(path.string() + ": neither a run folder (one with metrics.csv) nor a folder of runs");
    std::vector<fs::path> below;
    for (const auto& entry : fs::recursive_directory_iterator(path, fs::directory_options::skip_permission_denied))
      if (entry.is_directory() && is_run(entry.path())) below.push_back(entry.path());
    if (below.empty()) throw PlotError(path.string() + ": no run folder (one with metrics.csv) in it or below");
    std::sort(below.begin(), below.end());
    for (const fs::path& dir : below) add(dir);
  }
  return runs;
}

Run read_run(const fs::path& dir, const PlotOptions& options) {
  const toml::table config = parse_config(dir);
  Run run;
  run.dir = dir;
  run.name = config["experiment"]["name"].value_or(dir.string());
  flatten(config, "", run.config);
  const MetricsTable table = read_metrics(dir / "metrics.csv");
  run.rows = table.rows.size();
  if (run.rows == 0) return run;
  require_column(dir, table, options.x);
  const std::size_t x = *table.find(options.x);
  for (const std::string& column : plotted_columns(dir, table, options)) run.curves.push_back(curve_of(table, x, column));
  return run;
}

std::vector<RunGroup> group_runs(std::vector<Run> runs) {
  std::vector<RunGroup> groups;
  std::vector<FlatConfig> keys;  // per group
  for (Run& run : runs) {
    FlatConfig key = group_key(run);
    const auto at = static_cast<std::size_t>(std::find(keys.begin(), keys.end(), key) - keys.begin());
    if (at == keys.size()) {
      keys.push_back(std::move(key));
      groups.emplace_back();
    }
    groups[at].runs.push_back(std::move(run));
  }
  label_groups(groups, keys);
  return groups;
}

std::optional<double> value_at(const Curve& curve, double x) {
  if (curve.x.empty() || x < curve.x.front() || x > curve.x.back()) return std::nullopt;
  const auto i = static_cast<std::size_t>(std::lower_bound(curve.x.begin(), curve.x.end(), x) - curve.x.begin());
  if (curve.x[i] == x) return curve.y[i];
  const double t = (x - curve.x[i - 1]) / (curve.x[i] - curve.x[i - 1]);
  return curve.y[i - 1] + t * (curve.y[i] - curve.y[i - 1]);
}

PointStats stats_at(const std::vector<Curve>& curves, double x) {
  std::vector<double> values;
  for (const Curve& c : curves)
    if (const auto y = value_at(c, x)) values.push_back(*y);
  PointStats s;
  s.x = x;
  s.n = values.size();
  if (values.empty()) return s;
  for (double v : values) s.mean += v;
  s.mean /= static_cast<double>(s.n);
  if (s.n > 1) {
    double squares = 0;
    for (double v : values) squares += (v - s.mean) * (v - s.mean);
    s.stddev = std::sqrt(squares / static_cast<double>(s.n - 1));
  }
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  s.min = *lo;
  s.max = *hi;
  return s;
}

std::pair<double, double> band_at(const PointStats& p, Band band) {
  if (band == Band::Std) return {p.mean - p.stddev, p.mean + p.stddev};
  return {p.min, p.max};
}

std::vector<PointStats> aggregate(const std::vector<Curve>& curves) {
  std::vector<double> xs;
  for (const Curve& c : curves) xs.insert(xs.end(), c.x.begin(), c.x.end());
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::vector<PointStats> out;
  for (double x : xs) out.push_back(stats_at(curves, x));
  return out;
}

PlotData load_plot_data(const std::vector<fs::path>& paths, const PlotOptions& options, std::ostream& warnings) {
  std::vector<Run> runs;
  for (const fs::path& dir : find_runs(paths)) {
    Run run = read_run(dir, options);
    if (!has_points(run)) {
      const std::string metric = options.per_task ? per_task_prefix(options.metric) + "<task>" : options.metric;
      warnings << "warning: skipping run " << dir.string() << ": "
               << (run.rows == 0 ? "metrics.csv has no data rows" : "no row has a value of " + metric) << "\n";
      continue;
    }
    runs.push_back(std::move(run));
  }
  if (runs.empty()) throw PlotError("nothing to plot: no run has a value of " + options.metric);
  PlotData data;
  data.x_column = options.x;
  data.groups = group_runs(std::move(runs));
  data.panels = make_panels(data.groups, options);
  return data;
}

std::string plot_svg(const PlotData& data, const std::string& title, Band band) {
  const std::size_t columns = std::min(data.panels.size(), kPanelsPerRow);
  const std::size_t rows = (data.panels.size() + kPanelsPerRow - 1) / kPanelsPerRow;
  std::vector<std::string> legend;
  std::size_t longest = 0;
  for (const RunGroup& g : data.groups) {
    legend.push_back(g.label + " (n=" + std::to_string(g.runs.size()) + ")");
    longest = std::max(longest, legend.back().size());
  }
  const double legend_left = static_cast<double>(columns) * kPanelWidth + 8;
  const double width = legend_left + 40 + 7 * static_cast<double>(longest);
  const double height = kTitleHeight + std::max(static_cast<double>(rows) * kPanelHeight,
                                                kLegendRow * static_cast<double>(legend.size()) + kAreaTop + 10);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
      << "' font-family='sans-serif' font-size='12'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << kAreaLeft << "' y='22' font-size='15'>" << svg_escape(title) << "</text>\n";
  for (std::size_t p = 0; p < data.panels.size(); ++p)
    draw_panel(svg, static_cast<double>(p % kPanelsPerRow) * kPanelWidth,
               kTitleHeight + static_cast<double>(p / kPanelsPerRow) * kPanelHeight, data.panels[p], data.x_column, band);
  for (std::size_t g = 0; g < legend.size(); ++g) {
    const double y = kTitleHeight + kAreaTop + 12 + kLegendRow * static_cast<double>(g);
    svg << "<line x1='" << legend_left << "' x2='" << legend_left + 24 << "' y1='" << y - 4 << "' y2='" << y - 4
        << "' stroke='" << plot_colour(g) << "' stroke-width='2'/><text x='" << legend_left + 30 << "' y='" << y << "'>"
        << svg_escape(legend[g]) << "</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string plot_table(const PlotData& data, const std::vector<double>& at) {
  std::string md;
  for (const PlotPanel& panel : data.panels) {
    if (!panel.title.empty()) md += (md.empty() ? "### " : "\n### ") + panel.title + "\n\n";
    md += panel_table(data, panel, at);
  }
  return md;
}

std::vector<fs::path> write_plot(const fs::path& svg_file, const std::string& svg, std::ostream& warnings) {
  if (svg_file.has_parent_path()) fs::create_directories(svg_file.parent_path());
  write_file_atomically(svg_file, svg);
  std::vector<fs::path> written{svg_file};
  if (const auto png = rasterise(svg_file, warnings)) written.push_back(*png);
  return written;
}

}  // namespace ho2
