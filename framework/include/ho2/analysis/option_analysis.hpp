#pragma once
// The numbers and projections of one run's option analysis (HO2 paper, appendix A.1): option
// histogram and entropy, switch rate, and for the action, state and task spaces the
// silhouette score of the option labels and a 2-D view for Figure 10.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ho2/analysis/option_rollouts.hpp"
#include "ho2/analysis/points.hpp"
#include "ho2/analysis/tsne.hpp"
#include "ho2/env_spec.hpp"

namespace ho2 {

struct AnalysisSettings {
  // Observation groups that carry task information (paper, appendix B.4: target locations
  // and the task index); every other group is the state. When the simulator has
  // none of them, the task space is the one-hot task index.
  std::vector<std::string> task_groups = {"targets", "task"};
  int silhouette_points = 5000;  // steps the silhouette scores use (a uniform subsample beyond)
  int plot_points = 1000;        // steps projected and plotted (t-SNE is O(N^2))
  TsneSettings tsne;             // its seed also draws both subsamples
};

struct SpaceAnalysis {
  std::string name;                 // "actions", "states" or "tasks"
  std::vector<std::string> groups;  // observation groups it is made of (empty for actions)
  int dimensions = 0;
  std::optional<double> silhouette;  // empty when fewer than two options were used
  bool projected = false;            // plot is t-SNE's (else the space itself, at most 2-D)
  PointMatrix plot;                  // plot_points x 2
};

struct OptionAnalysis {
  int num_options = 0;
  std::int64_t steps = 0;
  std::int64_t episodes = 0;
  std::vector<std::int64_t> histogram;  // steps per option
  double entropy = 0;                   // of the histogram, nats
  double switch_rate = 0;
  std::vector<int> plot_options;  // the option of each plotted step
  SpaceAnalysis actions, states, tasks;
};

OptionAnalysis analyze_options(const OptionRollouts& rollouts, const EnvSpec& env, int num_options,
                               const AnalysisSettings& settings);

}  // namespace ho2
