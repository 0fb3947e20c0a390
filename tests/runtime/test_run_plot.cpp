// `ho2 plot` on synthetic run folders: seeds grouped by their config.toml, mean,
// std and min–max bands against hand-computed values, runs of unequal length,
// interpolation, --per-task panels, the --table output, tick labels, and the
// errors (missing column, empty runs, nonexistent path) with their exit codes.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ho2/runtime/learning_curve_plot.hpp"
#include "ho2/runtime/run_plot.hpp"

namespace fs = std::filesystem;
using namespace ho2;

namespace {

const fs::path kRoot = fs::temp_directory_path() / "ho2_test_run_plot";
constexpr double kNone = std::numeric_limits<double>::quiet_NaN();  // an empty cell

fs::path fresh(const std::string& name) {
  const fs::path dir = kRoot / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string config(const std::string& name, int seed, const std::string& mode = "sync") {
  return "[experiment]\nname = \"" + name + "\"\nseed = " + std::to_string(seed) + "\noutput = \"runs/s" +
         std::to_string(seed) + "\"\n\n[runner]\nmode = \"" + mode + "\"\ntasks = [\"a\", \"b\"]\n";
}

std::string cell(double v) {
  if (std::isnan(v)) return "";
  std::ostringstream s;
  s << v;
  return s.str();
}

// metrics.csv as the runtime writes it: eval columns last, so a row without an
// evaluation ends in empty cells. Per (env_steps, return) row: eval_return_a is
// the return, eval_return_b twice it, the success columns a hundredth of them.
std::string metrics(const std::vector<std::pair<double, double>>& rows) {
  std::string csv =
      "env_steps,learner_steps,wall_s,train_return_mean,eval_return_mean,eval_success_mean,eval_return_a,"
      "eval_success_a,eval_return_b,eval_success_b\n";
  for (const auto& [x, r] : rows) {
    const double b = std::isnan(r) ? kNone : 2 * r;
    csv += cell(x) + "," + cell(x / 8) + "," + cell(x / 1000) + ",1," + cell((r + b) / 2) + "," + cell((r + b) / 200) +
           "," + cell(r) + "," + cell(r / 100) + "," + cell(b) + "," + cell(b / 100) + "\n";
  }
  return csv;
}

void write_run(const fs::path& dir, const std::string& toml, const std::string& csv) {
  fs::create_directories(dir);
  std::ofstream(dir / "config.toml") << toml;
  std::ofstream(dir / "metrics.csv") << csv;
}

PlotOptions per_task_a(const std::string& metric = "eval_return_mean") {
  PlotOptions o;
  o.metric = metric;
  o.per_task = true;
  return o;
}

// eval_return_a of the runs, through per-task panel "a" (its values are the
// returns the tests write, not the mean over tasks).
PlotData load(const fs::path& root, std::ostream& warnings) { return load_plot_data({root}, per_task_a(), warnings); }

PlotData load(const fs::path& root) {
  std::ostringstream warnings;
  return load(root, warnings);
}

const std::vector<Curve>& curves_of(const PlotData& data, std::size_t group) { return data.panels.at(0).curves.at(group); }

int exit_code(const std::string& args, const fs::path& log) {
  const std::string command = std::string(HO2_CLI) + " " + args + " > " + (log.string() + ".out") + " 2> " +
                              (log.string() + ".err");
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("runs whose configs differ only in experiment.seed form one group") {
  const fs::path root = fresh("grouping");
  for (int seed : {1, 2, 3}) write_run(root / ("ho2-s" + std::to_string(seed)), config("ho2", seed), metrics({{0, 1}}));
  PlotData data = load(root);
  REQUIRE(data.groups.size() == 1);
  CHECK(data.groups[0].label == "ho2");
  CHECK(data.groups[0].runs.size() == 3);

  // Another setting makes another group; the same name gets the setting that differs.
  write_run(root / "ho2-async", config("ho2", 1, "async"), metrics({{0, 1}}));
  write_run(root / "more" / "mpo-s1", config("mpo", 1), metrics({{0, 1}}));
  data = load(root);
  REQUIRE(data.groups.size() == 3);
  CHECK(data.groups[0].label == "ho2 (runner.mode=async)");
  CHECK(data.groups[0].runs.size() == 1);
  CHECK(data.groups[1].label == "ho2 (runner.mode=sync)");
  CHECK(data.groups[1].runs.size() == 3);
  CHECK(data.groups[2].label == "mpo");
  CHECK(data.groups[2].runs.front().dir == root / "more" / "mpo-s1");  // found below a folder that is no run
}

TEST_CASE("the mean and its std and min-max bands over seeds") {
  const fs::path root = fresh("bands");
  write_run(root / "s1", config("ho2", 1), metrics({{0, 1}, {50, kNone}, {100, 2}, {200, 3}}));
  write_run(root / "s2", config("ho2", 2), metrics({{0, 3}, {100, 4}, {150, kNone}, {200, 8}}));
  write_run(root / "s3", config("ho2", 3), metrics({{0, 2}, {100, 6}, {200, 4}}));
  const PlotData data = load(root);
  REQUIRE(data.groups.size() == 1);
  const std::vector<PointStats> points = aggregate(curves_of(data, 0));
  REQUIRE(points.size() == 3);  // rows without an evaluation are no points
  CHECK(points[0].x == 0);
  CHECK(points[0].mean == doctest::Approx(2));
  CHECK(points[0].stddev == doctest::Approx(1));
  CHECK(points[1].mean == doctest::Approx(4));
  CHECK(points[1].stddev == doctest::Approx(2));
  // x = 200: 3, 8, 4. Mean 5; sample std sqrt(((3-5)² + (8-5)² + (4-5)²) / 2) = sqrt(7).
  CHECK(points[2].x == 200);
  CHECK(points[2].n == 3);
  CHECK(points[2].mean == doctest::Approx(5));
  CHECK(points[2].stddev == doctest::Approx(std::sqrt(7.0)));
  CHECK(band_at(points[2], Band::Std).first == doctest::Approx(5 - std::sqrt(7.0)));
  CHECK(band_at(points[2], Band::Std).second == doctest::Approx(5 + std::sqrt(7.0)));
  CHECK(band_at(points[2], Band::MinMax).first == 3);
  CHECK(band_at(points[2], Band::MinMax).second == 8);

  // One seed: a zero-width band.
  const PointStats one = stats_at({curves_of(data, 0)[0]}, 200);
  CHECK(one.n == 1);
  CHECK(one.mean == 3);
  CHECK(one.stddev == 0);

  // The other metric and x axis come from their own columns.
  PlotOptions success = per_task_a("eval_success_mean");
  success.x = "learner_steps";
  const PlotData s = load_plot_data({root}, success, std::cerr);
  REQUIRE(s.panels.size() == 2);
  CHECK(s.panels[0].column == "eval_success_a");
  CHECK(s.panels[1].title == "b");
  CHECK(stats_at(s.panels[0].curves[0], 25).mean == doctest::Approx(0.05));  // x = 200 / 8
  CHECK(stats_at(s.panels[1].curves[0], 25).mean == doctest::Approx(0.10));
}

TEST_CASE("runs of unequal length: the mean at x is over the runs that reach x") {
  const fs::path root = fresh("unequal");
  write_run(root / "long", config("ho2", 1), metrics({{0, 0}, {100, 10}, {200, 20}, {300, 30}}));
  write_run(root / "short", config("ho2", 2), metrics({{0, 2}, {100, 12}}));
  const PlotData data = load(root);
  const std::vector<PointStats> points = aggregate(curves_of(data, 0));
  REQUIRE(points.size() == 4);
  CHECK(points[1].n == 2);
  CHECK(points[1].mean == doctest::Approx(11));
  CHECK(points[1].stddev == doctest::Approx(std::sqrt(2.0)));
  CHECK(points[2].n == 1);
  CHECK(points[2].mean == doctest::Approx(20));
  CHECK(points[2].stddev == 0);
  CHECK(points[3].n == 1);
  CHECK(points[3].mean == doctest::Approx(30));
}

TEST_CASE("runs evaluated at other x values are interpolated within their own range only") {
  const Curve a{"m", {0, 100}, {0, 10}};
  const Curve b{"m", {50, 150}, {20, 40}};
  CHECK(value_at(b, 75) == doctest::Approx(25));
  CHECK_FALSE(value_at(b, 49).has_value());
  CHECK_FALSE(value_at(b, 151).has_value());
  const std::vector<PointStats> points = aggregate({a, b});
  REQUIRE(points.size() == 4);
  CHECK(points[0].n == 1);  // x = 0: b starts later
  CHECK(points[0].mean == 0);
  CHECK(points[1].n == 2);  // x = 50: a interpolated to 5, b 20
  CHECK(points[1].mean == doctest::Approx(12.5));
  CHECK(points[2].mean == doctest::Approx(20));  // x = 100: a 10, b interpolated to 30
  CHECK(points[3].n == 1);
  CHECK(points[3].mean == doctest::Approx(40));
}

TEST_CASE("--table: mean ± std (n) at the --at values, or at the last x all runs reach") {
  const fs::path root = fresh("table");
  write_run(root / "long", config("ho2", 1), metrics({{0, 0}, {100, 10}, {200, 20}, {300, 30}}));
  write_run(root / "short", config("ho2", 2), metrics({{0, 2}, {100, 12}}));
  write_run(root / "mpo", config("mpo", 1), metrics({{0, 2613.4}}));
  PlotOptions options;  // eval_return_mean: 1.5 times the returns written
  const PlotData data = load_plot_data({root}, options, std::cerr);
  CHECK(plot_table(data, {100, 300, 400}) ==
        "| group | env_steps=100 | env_steps=300 | env_steps=400 |\n"
        "|---|---|---|---|\n"
        "| ho2 | 16.5 ± 2.1 (n=2) | 45.0 ± 0.0 (n=1) | n/a |\n"
        "| mpo | n/a | n/a | n/a |\n");
  CHECK(plot_table(data, {}) ==
        "| group | env_steps | eval_return_mean |\n"
        "|---|---|---|\n"
        "| ho2 | 100 | 16.5 ± 2.1 (n=2) |\n"
        "| mpo | 0 | 3920 ± 0 (n=1) |\n");
}

TEST_CASE("axis tick labels print 0, not -0") {
  const fs::path root = fresh("ticks");
  write_run(root / "s1", config("ho2", 1), metrics({{0, 0}, {100000, 0.5}, {2000000, 1}}));
  std::string svg = plot_svg(load(root), "success", Band::Std);
  CHECK(svg.find(">0</text>") != std::string::npos);
  CHECK(svg.find(">-0") == std::string::npos);
  CHECK(svg.find(">2.0M</text>") != std::string::npos);  // x ticks in millions
  CHECK(svg.find(">eval_return_a</text>") != std::string::npos);  // y axis: the column
  CHECK(svg.find(">env_steps</text>") != std::string::npos);

  write_run(root / "s1", config("ho2", 1), metrics({{0, -1}, {100, 1}}));
  svg = plot_svg(load(root), "returns", Band::MinMax);
  CHECK(svg.find(">0</text>") != std::string::npos);
  CHECK(svg.find(">-0.5</text>") != std::string::npos);
  CHECK(svg.find(">-0<") == std::string::npos);
  CHECK(svg.find(">-0.0<") == std::string::npos);
}

// The run folder's own learning_curves.svg: ticks at multiples of the step (a zero
// tick reads 0 however the range falls), a labelled y axis.
TEST_CASE("learning_curves.svg prints 0, not -0 or a rounding residue, and labels its axes") {
  const fs::path file = fresh("curves") / "learning_curves.svg";
  std::vector<ho2::EvalResult> evals(3);
  const double returns[] = {-0.05, 0.5, 1.0};  // the first tick is ceil(-0.51) * 0.2 = -0
  for (std::size_t i = 0; i < evals.size(); ++i) {
    evals[i].env_steps = static_cast<std::int64_t>(i) * 3000;
    evals[i].return_mean = {returns[i]};
    evals[i].success_rate = {0.0};
  }
  ho2::write_learning_curves(file, "t", {"task"}, evals);
  const std::string svg = read(file);
  CHECK(svg.find("'end'>0</text>") != std::string::npos);
  CHECK(svg.find(">-0<") == std::string::npos);
  CHECK(svg.find("e-1") == std::string::npos);  // no residue such as 5.55112e-17
  CHECK(svg.find(">evaluation return</text>") != std::string::npos);
  CHECK(svg.find(">environment steps</text>") != std::string::npos);
}

TEST_CASE("a missing column is an error naming the run and the column; through ho2 plot, exit 2") {
  const fs::path root = fresh("missing");
  write_run(root / "s1", config("ho2", 1), metrics({{0, 1}}));
  PlotOptions options;
  options.metric = "eval_retrun_mean";
  try {
    load_plot_data({root}, options, std::cerr);
    FAIL("no error");
  } catch (const PlotError& e) {
    const std::string what = e.what();
    CHECK(what.find((root / "s1").string()) != std::string::npos);
    CHECK(what.find("no column eval_retrun_mean") != std::string::npos);
    CHECK(what.find("did you mean 'eval_return_mean'") != std::string::npos);
  }
  CHECK_THROWS_AS(load_plot_data({root}, per_task_a("train_return_mean"), std::cerr), PlotError);

  const fs::path log = root / "cli";
  CHECK(exit_code("plot " + root.string() + " --metric eval_retrun_mean --out " + (root / "p.svg").string(), log) == 2);
  CHECK(read(log.string() + ".err").find("no column eval_retrun_mean") != std::string::npos);
  CHECK_FALSE(fs::exists(root / "p.svg"));
  CHECK(exit_code("plot " + (root / "nonexistent").string(), log) == 2);
  CHECK(read(log.string() + ".err").find("no such file or folder") != std::string::npos);
  CHECK(exit_code("plot " + root.string() + " --x episodes", log) == 2);
}

TEST_CASE("an empty run is skipped with a warning; nothing left is an error") {
  const fs::path root = fresh("empty");
  write_run(root / "a-good", config("ho2", 1), metrics({{0, 1}, {100, 2}}));
  write_run(root / "b-header-only", config("ho2", 2), metrics({}));
  write_run(root / "c-no-eval", config("ho2", 3), metrics({{0, kNone}, {100, kNone}}));
  std::ostringstream warnings;
  const PlotData data = load(root, warnings);
  REQUIRE(data.groups.size() == 1);
  CHECK(data.groups[0].runs.size() == 1);
  CHECK(warnings.str().find("skipping run " + (root / "b-header-only").string() + ": metrics.csv has no data rows") !=
        std::string::npos);
  CHECK(warnings.str().find("skipping run " + (root / "c-no-eval").string() + ": no row has a value of eval_return_<task>") !=
        std::string::npos);

  CHECK_THROWS_AS(load_plot_data({root / "b-header-only", root / "c-no-eval"}, per_task_a(), warnings), PlotError);
  const fs::path log = root / "cli";
  CHECK(exit_code("plot " + (root / "b-header-only").string(), log) == 2);
  CHECK(read(log.string() + ".err").find("warning: skipping run") != std::string::npos);
}

TEST_CASE("ho2 plot writes the SVG, and with --table prints the table") {
  const fs::path root = fresh("cli");
  for (int seed : {1, 2}) write_run(root / ("s" + std::to_string(seed)), config("ho2", seed), metrics({{0, 1.0 * seed}, {100, 10.0 * seed}}));
  const fs::path log = root / "cli";
  REQUIRE(exit_code("plot " + root.string() + " --per-task --band minmax --title T --out " + (root / "out" / "p.svg").string(), log) == 0);
  CHECK(read(log.string() + ".out").find("written: " + (root / "out" / "p.svg").string()) != std::string::npos);
  const std::string svg = read(root / "out" / "p.svg");
  CHECK(svg.find(">T</text>") != std::string::npos);
  CHECK(svg.find(">ho2 (n=2)</text>") != std::string::npos);  // the legend
  CHECK(svg.find(">b</text>") != std::string::npos);           // the second task's panel

  REQUIRE(exit_code("plot " + root.string() + " --table --at 0,100", log) == 0);
  CHECK(read(log.string() + ".out") ==
        "| group | env_steps=0 | env_steps=100 |\n|---|---|---|\n| ho2 | 2.25 ± 1.06 (n=2) | 22.5 ± 10.6 (n=2) |\n");
  CHECK(exit_code("plot " + root.string() + " --at 100", log) == 2);  // --at needs --table
}
