#include "ho2/analysis/analysis_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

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

using Json = nlohmann::ordered_json;  // members keep the order they are written in

Json optional_number(const std::optional<double>& v) { return v ? Json(*v) : Json(); }
std::optional<double> read_optional(const Json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}

Json space_json(const SpaceAnalysis& s) {
  Json points = Json::array();
  for (Eigen::Index i = 0; i < s.plot.rows(); ++i) points.push_back({s.plot(i, 0), s.plot(i, 1)});
  return {{"groups", s.groups},
          {"dimensions", s.dimensions},
          {"projection", s.projected ? "t-SNE" : "none"},
          {"points", std::move(points)}};
}

SpaceAnalysis read_space(const std::string& name, const Json& j, const Json& scores) {
  SpaceAnalysis s;
  s.name = name;
  s.groups = j.at("groups").get<std::vector<std::string>>();
  s.dimensions = j.at("dimensions").get<int>();
  s.projected = j.at("projection").get<std::string>() == "t-SNE";
  s.silhouette = read_optional(scores.at(name));
  const Json& points = j.at("points");
  s.plot.resize(static_cast<Eigen::Index>(points.size()), 2);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 2; ++c)
      s.plot(static_cast<Eigen::Index>(i), c) = points.at(i).at(static_cast<std::size_t>(c)).get<double>();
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
  return {{"count", m.count}, {"mean", m.count ? Json(m.mean) : Json()}, {"std", m.count ? Json(m.stddev) : Json()}};
}

Json report_tree(const AnalysisReport& r) {
  const OptionAnalysis& a = r.analysis;
  Json scores = Json::object(), spaces = Json::object();
  for (const SpaceAnalysis* s : {&a.actions, &a.states, &a.tasks}) {
    scores[s->name] = optional_number(s->silhouette);
    spaces[s->name] = space_json(*s);
  }
  return {{"run", r.run},
          {"checkpoint", r.checkpoint},
          {"env_steps", r.env_steps},
          {"seed", r.seed},
          {"policy", r.policy},
          {"inference", r.inference},
          {"episodes_per_task", r.episodes_per_task},
          {"scenario",
           {{"body", r.scenario.body},
            {"information_asymmetry", r.scenario.information_asymmetry},
            {"limited_switches", r.scenario.limited_switches}}},
          {"settings",
           {{"task_groups", r.settings.task_groups},
            {"silhouette_points", r.settings.silhouette_points},
            {"plot_points", r.settings.plot_points},
            {"perplexity", r.settings.tsne.perplexity},
            {"tsne_iterations", r.settings.tsne.iterations},
            {"tsne_seed", r.settings.tsne.seed}}},
          {"steps", a.steps},
          {"episodes", a.episodes},
          {"num_options", a.num_options},
          {"option_histogram", a.histogram},
          {"option_entropy", a.entropy},
          {"switch_rate", a.switch_rate},
          {"cluster_score", std::move(scores)},
          {"spaces", std::move(spaces)},
          {"plot_options", a.plot_options}};
}

AnalysisReport report_from_tree(const Json& j) {
  AnalysisReport r;
  r.run = j.at("run").get<std::string>();
  r.checkpoint = j.at("checkpoint").get<std::string>();
  r.env_steps = j.at("env_steps").get<std::int64_t>();
  r.seed = j.at("seed").get<std::int64_t>();
  r.policy = j.at("policy").get<std::string>();
  r.inference = j.at("inference").get<std::string>();
  r.episodes_per_task = j.at("episodes_per_task").get<int>();
  const Json& scenario = j.at("scenario");
  r.scenario.body = scenario.at("body").get<std::string>();
  r.scenario.information_asymmetry = scenario.at("information_asymmetry").get<bool>();
  r.scenario.limited_switches = scenario.at("limited_switches").get<bool>();
  const Json& settings = j.at("settings");
  r.settings.task_groups = settings.at("task_groups").get<std::vector<std::string>>();
  r.settings.silhouette_points = settings.at("silhouette_points").get<int>();
  r.settings.plot_points = settings.at("plot_points").get<int>();
  r.settings.tsne.perplexity = settings.at("perplexity").get<double>();
  r.settings.tsne.iterations = settings.at("tsne_iterations").get<int>();
  r.settings.tsne.seed = settings.at("tsne_seed").get<std::uint64_t>();
  OptionAnalysis& a = r.analysis;
  a.steps = j.at("steps").get<std::int64_t>();
  a.episodes = j.at("episodes").get<std::int64_t>();
  a.num_options = j.at("num_options").get<int>();
  a.histogram = j.at("option_histogram").get<std::vector<std::int64_t>>();
  a.entropy = j.at("option_entropy").get<double>();
  a.switch_rate = j.at("switch_rate").get<double>();
  const Json& scores = j.at("cluster_score");
  const Json& spaces = j.at("spaces");
  a.actions = read_space("actions", spaces.at("actions"), scores);
  a.states = read_space("states", spaces.at("states"), scores);
  a.tasks = read_space("tasks", spaces.at("tasks"), scores);
  a.plot_options = j.at("plot_options").get<std::vector<int>>();
  return r;
}

}  // namespace

std::string report_json(const AnalysisReport& report) { return report_tree(report).dump(2) + "\n"; }

AnalysisReport report_from_json(std::string_view text) {
  try {
    return report_from_tree(Json::parse(text));
  } catch (const nlohmann::json::exception& e) {
    throw JsonError(e.what());
  }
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

std::string comparison_json(const std::vector<ComparisonRow>& rows) {
  Json scenarios = Json::array();
  for (const ComparisonRow& r : rows)
    scenarios.push_back({{"body", r.scenario.body},
                         {"information_asymmetry", r.scenario.information_asymmetry},
                         {"limited_switches", r.scenario.limited_switches},
                         {"runs", r.runs},
                         {"option_entropy", summary_json(r.entropy)},
                         {"switch_rate", summary_json(r.switch_rate)},
                         {"cluster_score",
                          {{"actions", summary_json(r.actions)},
                           {"states", summary_json(r.states)},
                           {"tasks", summary_json(r.tasks)}}}});
  return Json{{"scenarios", std::move(scenarios)}}.dump(2) + "\n";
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
