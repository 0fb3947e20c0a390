// The online option draw (see option_sampling.hpp).
#include "ho2/options/option_sampling.hpp"

#include <stdexcept>
#include <string>

namespace ho2 {

int draw_option(OptionState& state, std::span<const float> controller_probs, std::span<const float> termination_probs,
                Rng& rng, const SwitchLimit& limit) {
  const int k = static_cast<int>(controller_probs.size());
  if (!termination_probs.empty() && static_cast<int>(termination_probs.size()) != k)
    throw std::invalid_argument("draw_option: " + std::to_string(termination_probs.size()) +
                                " termination probabilities for " + std::to_string(k) + " options");
  if (state.option >= k && k > 1)
    throw std::invalid_argument("draw_option: previous option " + std::to_string(state.option) + " outside [0, " +
                                std::to_string(k) + ")");
  const bool limited = limit.max_switches >= 0;
  if (limited && limit.window < 1) throw std::invalid_argument("draw_option: a switch limit needs a window >= 1");

  if (state.option < 0 || (limited && state.steps_in_window >= limit.window)) {
    state.switches = 0;
    state.steps_in_window = 0;
  }
  int option = 0;
  if (k > 1) {
    if (state.option < 0) {
      option = rng.categorical(controller_probs);
    } else {
      const bool may_switch = !limited || state.switches < limit.max_switches;
      const double beta = termination_probs.empty() ? 1.0 : double(termination_probs[state.option]);
      // The uniform is drawn whether or not the limit binds, so that a seed gives the
      // same stream of draws under any limit.
      const bool terminate = rng.uniform() < beta && may_switch;
      if (terminate) {
        option = rng.categorical(controller_probs);
        ++state.switches;
      } else {
        option = state.option;
      }
    }
  }
  state.option = option;
  ++state.steps_in_window;
  return option;
}

}  // namespace ho2
