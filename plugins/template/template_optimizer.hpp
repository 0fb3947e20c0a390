#pragma once
// Start here for an optimizer: critic-free reward-weighted maximum likelihood.
//
// Each learner step fits the policy to the replayed behaviour, weighting every valid
// step by a softmax of its reward for the segment's task:
//   w_r = exp(r_r / temperature) / sum_valid exp(r / temperature),
//   loss = -sum_r w_r [log pi_L(a_r | s_r, o_r) + log pi_C(o_r | s_r)],
// where o_r is the executed option (the pi_C term only when the policy has a
// controller). One Adam step follows, after clipping the global gradient norm. With
// a very high temperature this is plain behaviour cloning. The target policy is kept
// equal to the online one (this optimizer has no use for a lagged copy).
#include <array>
#include <iosfwd>
#include <vector>

#include "ho2/abi.hpp"
#include "ho2/ad/adam.hpp"
#include "ho2/ad/tape.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

inline constexpr std::array<SettingSpec, 3> kTemplateOptimizerSettings = {{
    {"learning_rate", SettingType::Float, "1e-3", 1.0e-7, 1.0, "Adam learning rate of the policy", nullptr},
    {"temperature", SettingType::Float, "1.0", 1.0e-3, 1.0e6,
     "reward temperature of the step weights (large: behaviour cloning)", nullptr},
    {"max_grad_norm", SettingType::Float, "40.0", 1.0e-3, 1.0e6, "global gradient norm clip of the policy", nullptr},
}};

class TemplateOptimizer final : public Optimizer {
 public:
  TemplateOptimizer(const Settings& settings, const OptimizerContext& context);

  // weighted_nll (the loss), weight_ess (effective sample size of the weights w_r) and
  // grad_norm (before clipping); meanings in metric_info().
  std::vector<MetricInfo> metric_info() const override;
  Metrics step(const SegmentBatch& batch) override;
  // The only learned state besides the policy: Adam's moments and step count, as a
  // framework tensor archive (ho2/ad/serialization.hpp).
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

 private:
  void compute_weights(const SegmentBatch& batch);

  OptimizerContext context_;
  double temperature_;
  double max_grad_norm_;
  Adam adam_;
  // Reused across steps so that a learner step with repeating shapes allocates little.
  Tape tape_;
  Matrix observations_;         // the T*B rows s_0 .. s_{T-1}
  Matrix weights_;              // T*B x 1
  std::vector<int> row_tasks_;  // T*B
};

}  // namespace ho2
