#pragma once
// The online option draw shared by the inference engines' act():
// o_0 ~ pi_C(. | s_0); afterwards the previous option terminates with probability
// beta(s_t, o_{t-1}) and a terminated option is replaced by a draw from pi_C(. | s_t)
// (docs/algorithm.md, "The option policy"). A termination counts as a switch even when pi_C draws
// the same option again (HO2 paper, Eq. 17).
#include <span>

#include "ho2/inference_engine.hpp"
#include "ho2/rng.hpp"

namespace ho2 {

struct SwitchLimit {
  int max_switches = -1;  // -1: unlimited
  int window = 0;         // steps after which the switch count restarts (> 0 when limited)
};

// Draws o_t, updates `state` (option, switches, steps_in_window) and returns o_t.
// K == 1 (at most one controller probability) always gives option 0. An empty
// `termination_probs` means beta == 1 (mixture: a fresh draw every step). Under a
// limit, an option that has used up the window's switches continues. Throws
// std::invalid_argument on sizes that disagree or a previous option out of range.
int draw_option(OptionState& state, std::span<const float> controller_probs, std::span<const float> termination_probs,
                Rng& rng, const SwitchLimit& limit = {});

}  // namespace ho2
