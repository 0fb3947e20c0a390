#include "ho2/analysis/analysis_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace ho2 {

Scenario scenario_of(const ExperimentConfig& config, const EnvSpec& env) {
  Scenario s;
  const Settings& sim = config.simulator.settings;
  s.body = sim.has("body") ? sim.get_string("body") : config.simulator.plugin;
  std::set<std::string> every;
  for (const ObservationGroup& g : env.groups) every.insert(g.name);
  std::vector<std::set<std::string>> parts;
  for (const auto& [key, value] : config.policy.settings.values()) {
    const auto* groups = std::get_if<std::vector<std::string>>(&value);
    if (!groups || key.size() < 7 || key.compare(key.size() - 7, 7, "_groups") != 0) continue;
    parts.push_back(groups->empty() ? every : std::set<std::string>(groups->begin(), groups->end()));
  }
  s.information_asymmetry = std::adjacent_find(parts.begin(), parts.end(), std::not_equal_to<>()) != parts.end();
  s.limited_switches = config.inference.plugin == "limited_switches";
  return s;
}

namespace {

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(); }
std::optional<double> read_optional(const Json& j) {
  if (j.is_null()) return std::nullopt;
  return j.as_number();
}

Json strings(const std::vector<std::string>& v) {
  Json::Array a(v.begin(), v.end());
  return a;
}
std::vector<std::string> read_strings(const Json& j) {
  std::vector<std::string> v;
  for (const Json& s : j.as_array()) v.push_back(s.as_string());
  return v;
}

Json space_json(const SpaceAnalysis& s) {
  Json j;
  j.set("groups", strings(s.groups));
  j.set("dimensions", s.dimensions);
  j.set("projection", s.projected ? "t-SNE" : "none");
  Json::Array points;
  for (Eigen::Index i = 0; i < s.plot.rows(); ++i) points.push_back(Json::Array{s.plot(i, 0), s.plot(i, 1)});
  j.set("points", std::move(points));
  return j;
}

SpaceAnalysis read_space(const std::string& name, const Json& j, const Json& scores) {
  SpaceAnalysis s;
  s.name = name;
  s.groups = read_strings(j["groups"]);
  s.dimensions = static_cast<int>(j["dimensions"].as_number());
  s.projected = j["projection"].as_string() == "t-SNE";
  s.silhouette = read_optional(scores[name]);
  const Json::Array& points = j["points"].as_array();
  s.plot.resize(static_cast<Eigen::Index>(points.size()), 2);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 2; ++c) s.plot(static_cast<Eigen::Index>(i), c) = points[i].as_array().at(static_cast<std::size_t>(c)).as_number();
  return s;
}

MetricSummary summarise(const std::vector<double>& values) {
  MetricSummary m;
  m.count = static_cast<int>(values.size());
  if (values.empty()) return m;
  for (double v : values) m.mean += v;
  m.mean /= m.count;
  if (m.count > 1) {
    double ss = 0;
    for (double v : values) ss += (v - m.mean) * (v - m.mean);
    m.stddev = std::sqrt(ss / (m.count - 1));
  }
  return m;
}

std::string cell(const MetricSummary& m) {
  if (m.count == 0) return "n/a";
  char buf[64];
  if (m.count == 1) std::snprintf(buf, sizeof buf, "%.3f", m.mean);
  else std::snprintf(buf, sizeof buf, "%.3f ± %.3f", m.mean, m.stddev);
  return buf;
}

Json summary_json(const MetricSummary& m) {
  Json j;
  j.set("count", m.count);
  j.set("mean", m.count ? Json(m.mean) : Json());
  j.set("std", m.count ? Json(m.stddev) : Json());
  return j;
}

}  // namespace

Json report_json(const AnalysisReport& r) {
  const OptionAnalysis& a = r.analysis;
  Json j;
  j.set("run", r.run);
  j.set("checkpoint", r.checkpoint);
  j.set("env_steps", r.env_steps);
  j.set("seed", r.seed);
  j.set("policy", r.policy);
  j.set("inference", r.inference);
  j.set("episodes_per_task", r.episodes_per_task);
  Json& scenario = j.set("scenario", Json());
  scenario.set("body", r.scenario.body);
  scenario.set("information_asymmetry", r.scenario.information_asymmetry);
  scenario.set("limited_switches", r.scenario.limited_switches);
  Json& settings = j.set("settings", Json());
  settings.set("task_groups", strings(r.settings.task_groups));
  settings.set("silhouette_points", r.settings.silhouette_points);
  settings.set("plot_points", r.settings.plot_points);
  settings.set("perplexity", r.settings.tsne.perplexity);
  settings.set("tsne_iterations", r.settings.tsne.iterations);
  settings.set("tsne_seed", static_cast<std::int64_t>(r.settings.tsne.seed));
  j.set("steps", a.steps);
  j.set("episodes", a.episodes);
  j.set("num_options", a.num_options);
  j.set("option_histogram", Json::Array(a.histogram.begin(), a.histogram.end()));
  j.set("option_entropy", a.entropy);
  j.set("switch_rate", a.switch_rate);
  Json& scores = j.set("cluster_score", Json());
  for (const SpaceAnalysis* s : {&a.actions, &a.states, &a.tasks}) scores.set(s->name, optional_number(s->silhouette));
  Json& spaces = j.set("spaces", Json());
  for (const SpaceAnalysis* s : {&a.actions, &a.states, &a.tasks}) spaces.set(s->name, space_json(*s));
  j.set("plot_options", Json::Array(a.plot_options.begin(), a.plot_options.end()));
  return j;
}

AnalysisReport report_from_json(const Json& j) {
  AnalysisReport r;
  r.run = j["run"].as_string();
  r.checkpoint = j["checkpoint"].as_string();
  r.env_steps = static_cast<std::int64_t>(j["env_steps"].as_number());
  r.seed = static_cast<std::int64_t>(j["seed"].as_number());
  r.policy = j["policy"].as_string();
  r.inference = j["inference"].as_string();
  r.episodes_per_task = static_cast<int>(j["episodes_per_task"].as_number());
  r.scenario.body = j["scenario"]["body"].as_string();
  r.scenario.information_asymmetry = j["scenario"]["information_asymmetry"].as_bool();
  r.scenario.limited_switches = j["scenario"]["limited_switches"].as_bool();
  const Json& settings = j["settings"];
  r.settings.task_groups = read_strings(settings["task_groups"]);
  r.settings.silhouette_points = static_cast<int>(settings["silhouette_points"].as_number());
  r.settings.plot_points = static_cast<int>(settings["plot_points"].as_number());
  r.settings.tsne.perplexity = settings["perplexity"].as_number();
  r.settings.tsne.iterations = static_cast<int>(settings["tsne_iterations"].as_number());
  r.settings.tsne.seed = static_cast<std::uint64_t>(settings["tsne_seed"].as_number());
  OptionAnalysis& a = r.analysis;
  a.steps = static_cast<std::int64_t>(j["steps"].as_number());
  a.episodes = static_cast<std::int64_t>(j["episodes"].as_number());
  a.num_options = static_cast<int>(j["num_options"].as_number());
  for (const Json& c : j["option_histogram"].as_array()) a.histogram.push_back(static_cast<std::int64_t>(c.as_number()));
  a.entropy = j["option_entropy"].as_number();
  a.switch_rate = j["switch_rate"].as_number();
  const Json& scores = j["cluster_score"];
  a.actions = read_space("actions", j["spaces"]["actions"], scores);
  a.states = read_space("states", j["spaces"]["states"], scores);
  a.tasks = read_space("tasks", j["spaces"]["tasks"], scores);
  for (const Json& o : j["plot_options"].as_array()) a.plot_options.push_back(static_cast<int>(o.as_number()));
  return r;
}

std::vector<ComparisonRow> compare_reports(const std::vector<AnalysisReport>& reports) {
  std::map<std::string, int> body_order;
  for (const AnalysisReport& r : reports) body_order.emplace(r.scenario.body, static_cast<int>(body_order.size()));
  auto key = [&](const Scenario& s) { return std::tuple(s.limited_switches, body_order[s.body], s.information_asymmetry); };
  std::map<std::tuple<bool, int, bool>, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < reports.size(); ++i) groups[key(reports[i].scenario)].push_back(i);
  std::vector<ComparisonRow> rows;
  for (const auto& [k, members] : groups) {
    ComparisonRow row;
    row.scenario = reports[members.front()].scenario;
    row.members = members;
    std::vector<double> entropy, switches, actions, states, tasks;
    for (std::size_t i : members) {
      const AnalysisReport* r = &reports[i];
      row.runs.push_back(r->run);
      entropy.push_back(r->analysis.entropy);
      switches.push_back(r->analysis.switch_rate);
      if (r->analysis.actions.silhouette) actions.push_back(*r->analysis.actions.silhouette);
      if (r->analysis.states.silhouette) states.push_back(*r->analysis.states.silhouette);
      if (r->analysis.tasks.silhouette) tasks.push_back(*r->analysis.tasks.silhouette);
    }
    row.entropy = summarise(entropy);
    row.switch_rate = summarise(switches);
    row.actions = summarise(actions);
    row.states = summarise(states);
    row.tasks = summarise(tasks);
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string comparison_markdown(const std::vector<ComparisonRow>& rows) {
  std::ostringstream md;
  md << "| Switches | Body | IA | Seeds | Option entropy | Switch rate | Cluster score (actions) | "
        "Cluster score (states) | Cluster score (tasks) |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const ComparisonRow& r : rows)
    md << "| " << (r.scenario.limited_switches ? "Limited Switches" : "Regular") << " | " << r.scenario.body << " | "
       << (r.scenario.information_asymmetry ? "With IA" : "No IA") << " | " << r.runs.size() << " | " << cell(r.entropy)
       << " | " << cell(r.switch_rate) << " | " << cell(r.actions) << " | " << cell(r.states) << " | " << cell(r.tasks)
       << " |\n";
  return md.str();
}

Json comparison_json(const std::vector<ComparisonRow>& rows) {
  Json::Array out;
  for (const ComparisonRow& r : rows) {
    Json j;
    j.set("body", r.scenario.body);
    j.set("information_asymmetry", r.scenario.information_asymmetry);
    j.set("limited_switches", r.scenario.limited_switches);
    j.set("runs", strings(r.runs));
    j.set("option_entropy", summary_json(r.entropy));
    j.set("switch_rate", summary_json(r.switch_rate));
    Json& scores = j.set("cluster_score", Json());
    scores.set("actions", summary_json(r.actions));
    scores.set("states", summary_json(r.states));
    scores.set("tasks", summary_json(r.tasks));
    out.push_back(std::move(j));
  }
  Json j;
  j.set("scenarios", std::move(out));
  return j;
}

std::string report_markdown(const AnalysisReport& r) {
  const OptionAnalysis& a = r.analysis;
  std::ostringstream md;
  md << "# Option analysis: " << r.run << "\n\n"
     << "Checkpoint `" << r.checkpoint << "` (" << r.env_steps << " env steps), policy `" << r.policy << "`, inference `"
     << r.inference << "`, seed " << r.seed << "; " << r.episodes_per_task << " evaluation episodes per task, "
     << a.episodes << " episodes, " << a.steps << " steps. Columns as in the HO2 paper's Table 2: entropy of the option "
     << "histogram (nats), switch rate, silhouette score of the option labels in each space.\n\n"
     << comparison_markdown(compare_reports({r})) << "\n"
     << "| Option | Steps | Fraction |\n|---|---|---|\n";
  for (int o = 0; o < a.num_options; ++o) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", static_cast<double>(a.histogram[static_cast<std::size_t>(o)]) / static_cast<double>(a.steps));
    md << "| " << o << " | " << a.histogram[static_cast<std::size_t>(o)] << " | " << buf << " |\n";
  }
  md << "\nSpaces: actions (" << a.actions.dimensions << "-D), states (";
  for (std::size_t i = 0; i < a.states.groups.size(); ++i) md << (i ? ", " : "") << a.states.groups[i];
  md << "; " << a.states.dimensions << "-D), tasks (";
  for (std::size_t i = 0; i < a.tasks.groups.size(); ++i) md << (i ? ", " : "") << a.tasks.groups[i];
  md << "; " << a.tasks.dimensions << "-D).\n";
  return md.str();
}

}  // namespace ho2
