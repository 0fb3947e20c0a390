#include "ho2/analysis/option_analysis.hpp"

#include <utility>
#include <set>
#include <stdexcept>

#include "ho2/analysis/option_statistics.hpp"
#include "ho2/analysis/silhouette.hpp"

namespace ho2 {

namespace {

// A space is a list of column ranges of the recording; the action space is one
// range of the actions, a state or task space ranges of the observation.
struct Space {
  SpaceAnalysis info;
  const std::vector<float>* source = nullptr;
  int stride = 0;
  std::vector<std::pair<int, int>> ranges;  // (offset, size)
  bool one_hot_task = false;

  PointMatrix rows(const OptionRollouts& r, const std::vector<std::size_t>& steps) const {
    PointMatrix m(static_cast<Eigen::Index>(steps.size()), info.dimensions);
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      if (one_hot_task) {
        m.row(row).setZero();
        m(row, r.tasks[steps[i]]) = 1;
        continue;
      }
      Eigen::Index c = 0;
      for (const auto& [offset, size] : ranges)
        for (int k = 0; k < size; ++k) m(row, c++) = (*source)[steps[i] * static_cast<std::size_t>(stride) + static_cast<std::size_t>(offset + k)];
    }
    return m;
  }
};

std::vector<Space> spaces_of(const OptionRollouts& r, const EnvSpec& env, const AnalysisSettings& settings) {
  Space actions, states, tasks;
  actions.info = {"actions", {}, r.action_size, {}, false, {}};
  actions.source = &r.actions;
  actions.stride = r.action_size;
  actions.ranges = {{0, r.action_size}};
  states.info.name = "states";
  tasks.info.name = "tasks";
  states.source = tasks.source = &r.observations;
  states.stride = tasks.stride = r.observation_size;
  const std::set<std::string> task_groups(settings.task_groups.begin(), settings.task_groups.end());
  for (const ObservationGroup& g : env.groups) {
    Space& s = task_groups.count(g.name) ? tasks : states;
    s.info.groups.push_back(g.name);
    s.info.dimensions += g.size;
    s.ranges.emplace_back(g.offset, g.size);
  }
  if (tasks.ranges.empty()) {
    tasks.one_hot_task = true;
    tasks.info.groups = {"task index (one-hot)"};
    tasks.info.dimensions = env.num_tasks();
  }
  return {actions, states, tasks};
}

std::vector<int> options_at(const OptionRollouts& r, const std::vector<std::size_t>& steps) {
  std::vector<int> o;
  o.reserve(steps.size());
  for (std::size_t i : steps) o.push_back(r.options[i]);
  return o;
}

}  // namespace

OptionAnalysis analyze_options(const OptionRollouts& r, const EnvSpec& env, int num_options,
                               const AnalysisSettings& settings) {
  if (r.steps() == 0) throw std::invalid_argument("option analysis: the recording has no steps");
  OptionAnalysis a;
  a.num_options = num_options;
  a.steps = static_cast<std::int64_t>(r.steps());
  a.episodes = static_cast<std::int64_t>(std::set<int>(r.episodes.begin(), r.episodes.end()).size());
  a.histogram = option_histogram(r.options, num_options);
  a.entropy = histogram_entropy(a.histogram);
  a.switch_rate = switch_rate(r.options, r.episodes);

  Rng rng(settings.tsne.seed);
  Rng silhouette_rng = rng.split(1), plot_rng = rng.split(2);
  const auto scored = subsample(r.steps(), static_cast<std::size_t>(settings.silhouette_points), silhouette_rng);
  const auto plotted = subsample(r.steps(), static_cast<std::size_t>(settings.plot_points), plot_rng);
  const std::vector<int> scored_options = options_at(r, scored);
  a.plot_options = options_at(r, plotted);
  std::vector<Space> spaces = spaces_of(r, env, settings);
  for (Space& s : spaces) {
    s.info.silhouette = silhouette_score(s.rows(r, scored), scored_options);
    const PointMatrix view = s.rows(r, plotted);
    s.info.projected = s.info.dimensions > 2;
    if (s.info.projected) {
      s.info.plot = tsne(view, settings.tsne);
    } else {  // 1-D spaces lie on the x axis
      s.info.plot = PointMatrix::Zero(view.rows(), 2);
      s.info.plot.leftCols(view.cols()) = view;
    }
  }
  a.actions = std::move(spaces[0].info);
  a.states = std::move(spaces[1].info);
  a.tasks = std::move(spaces[2].info);
  return a;
}

}  // namespace ho2
