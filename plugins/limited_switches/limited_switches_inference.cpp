#include "limited_switches_inference.hpp"

#include "ho2/options/segment_filter.hpp"

namespace ho2 {

LimitedSwitchesInference::LimitedSwitchesInference(const Settings& settings)
    : action_conditioning_(settings.get_bool("action_conditioning")),
      limit_{static_cast<int>(settings.get_int("max_switches")), static_cast<int>(settings.get_int("window"))} {}

Var LimitedSwitchesInference::log_posterior(Tape& tape, const SegmentInput& input) {
  return option_filter(tape, segment_filter_input(tape, input, action_conditioning_, limit_.max_switches));
}

int LimitedSwitchesInference::act(OptionState& state, std::span<const float> controller_probs,
                                  std::span<const float> termination_probs, Rng& rng) {
  return draw_option(state, controller_probs, termination_probs, rng, limit_);
}

}  // namespace ho2
