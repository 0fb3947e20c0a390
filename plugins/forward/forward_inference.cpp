#include "forward_inference.hpp"

#include "ho2/options/option_sampling.hpp"
#include "ho2/options/segment_filter.hpp"

namespace ho2 {

ForwardInference::ForwardInference(const Settings& settings)
    : action_conditioning_(settings.get_bool("action_conditioning")) {}

Var ForwardInference::log_posterior(Tape& tape, const SegmentInput& input) {
  return option_filter(tape, segment_filter_input(tape, input, action_conditioning_, -1));
}

int ForwardInference::act(OptionState& state, std::span<const float> controller_probs,
                          std::span<const float> termination_probs, Rng& rng) {
  return draw_option(state, controller_probs, termination_probs, rng);
}

}  // namespace ho2
