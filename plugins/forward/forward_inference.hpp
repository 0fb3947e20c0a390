#pragma once
// ForwardInference: the HO2 option posterior alpha_t(o) = p(o_t | h_t) over replayed
// segments by the exact forward recursion (docs/algorithm.md, "Inference"), optionally
// without the action-likelihood factor (HO2 paper, appendix A.4).
#include "ho2/inference_engine.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class ForwardInference final : public InferenceEngine {
 public:
  explicit ForwardInference(const Settings& settings);

  Var log_posterior(Tape& tape, const SegmentInput& input) override;
  int act(OptionState& state, std::span<const float> controller_probs, std::span<const float> termination_probs,
          Rng& rng) override;

 private:
  bool action_conditioning_;
};

}  // namespace ho2
