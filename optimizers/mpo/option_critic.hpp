#pragma once
// The critic Q(s, a, o) of HO2 / RHPO / MPO (docs/algorithm.md, "Critic"; HO2 paper, Tables 3, 4):
// input [observation, tanh(action), one-hot(option)], a torso whose first layer is
// layer-normalised and squashed by tanh, elu elsewhere, then per-task heads (hidden
// layers `head` followed by a scalar output), one head per task. Camera images go
// through a conv torso first (HO2 paper, B.2), its features beside the float
// observation.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ho2/ad/conv_torso.hpp"
#include "ho2/ad/modules.hpp"
#include "ho2/env_spec.hpp"

namespace ho2::mpo {

struct CriticShape {
  int observation_size = 0;  // float observation columns; the images follow them
  int action_size = 0;
  int num_options = 1;
  int num_tasks = 1;
  std::vector<int> torso;  // hidden widths of the shared torso (at least one)
  std::vector<int> head;   // hidden widths of every task head (may be empty)
  StackedImages images;    // the input's camera images (empty: none)
  ConvTorsoSpec conv;      // their torso
};

template <class T>
class BasicOptionCritic {
 public:
  // Registers every layer in `params` under "critic.*".
  BasicOptionCritic(BasicParameterSet<T>& params, const CriticShape& shape, Rng& rng);

  // Q of R rows: observation R x (obs_size + image columns), action R x A, option[r] in [0, K),
  // task[r] in [0, num_tasks). Returns R x 1. Const and free of scratch state, so
  // threads may evaluate one critic on tapes of their own at the same time.
  BasicVar<T> operator()(BasicVar<T> observation, BasicVar<T> action, std::span<const int> option,
                         std::span<const int> task) const;

  // The same Q in two parts, for many actions and options at each state (the E-step's
  // samples): state_share(observation) is the observation's share of the first layer
  // (R x torso width, computed once per state: the conv torso too), and
  // from_state_share(share, action, option, task) finishes R rows whose row r
  // belongs to share row r.
  BasicVar<T> state_share(BasicVar<T> observation) const { return torso_.leading(state_input(observation)); }
  BasicVar<T> from_state_share(BasicVar<T> share, BasicVar<T> action, std::span<const int> option,
                               std::span<const int> task) const;

 private:
  // [tanh(action), one-hot(option)], the inputs after the observation, checked per row.
  BasicVar<T> action_inputs(BasicVar<T> action, std::span<const int> option, std::span<const int> task) const;
  // The observation as the torso reads it: the float columns, then the conv
  // features of the images (the observation itself when there are none).
  BasicVar<T> state_input(BasicVar<T> observation) const;
  // The task heads on the torso's output.
  BasicVar<T> heads(BasicVar<T> x, std::span<const int> task) const;

  int num_options_;
  int observation_size_;
  std::vector<int> image_columns_;
  std::optional<BasicConvTorso<T>> conv_;
  BasicMlp<T> torso_;
  std::vector<BasicMultiHeadLinear<T>> heads_;  // hidden head layers, then the output
};

using OptionCritic = BasicOptionCritic<float>;

extern template class BasicOptionCritic<float>;
extern template class BasicOptionCritic<double>;

}  // namespace ho2::mpo
