#pragma once
// Start here for an inference engine: the prior-only posterior.
//
// log_posterior returns alpha_t(o) = pi_C(o | s_t) for every replayed step: the
// posterior of a mixture policy (RHPO), where a fresh option is drawn every step and
// nothing of the past is informative once s_t is known. It ignores actions and
// terminations; an engine for options that persist (HO2) runs the forward recursion
// instead (see plugins/forward). A flat policy (K = 1) gets alpha = 1. act() draws
// options online with the framework's draw_option (terminations as given).
#include <array>
#include <span>

#include "ho2/abi.hpp"
#include "ho2/inference_engine.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

// No settings: an empty table still has to be declared and registered.
inline constexpr std::array<SettingSpec, 0> kTemplateInferenceSettings = {};

class TemplateInference final : public InferenceEngine {
 public:
  explicit TemplateInference(const Settings& settings);

  Var log_posterior(Tape& tape, const SegmentInput& input) override;
  int act(OptionState& state, std::span<const float> controller_probs, std::span<const float> termination_probs,
          Rng& rng) override;
};

}  // namespace ho2
