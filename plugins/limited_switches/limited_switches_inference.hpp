#pragma once
// LimitedSwitchesInference: the option posterior with at most `max_switches`
// terminations per segment (HO2 paper, Eq. 17, C.3; B.1 uses 2 per sequence of 8, B.3 4
// per 16). The forward recursion runs over (option, switch count) and marginalises
// the count; acting enforces the same limit over windows of `window` steps.
#include "ho2/options/option_sampling.hpp"
#include "ho2/inference_engine.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class LimitedSwitchesInference final : public InferenceEngine {
 public:
  explicit LimitedSwitchesInference(const Settings& settings);

  Var log_posterior(Tape& tape, const SegmentInput& input) override;
  int act(OptionState& state, std::span<const float> controller_probs, std::span<const float> termination_probs,
          Rng& rng) override;

 private:
  bool action_conditioning_;
  SwitchLimit limit_;
};

}  // namespace ho2
