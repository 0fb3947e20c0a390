#pragma once
// Glue from the InferenceEngine interface to the option filter: checks a replayed
// segment against its policy output and builds the filter's input.
#include "ho2/options/option_filter.hpp"
#include "ho2/inference_engine.hpp"

namespace ho2 {

// Throws std::invalid_argument unless `input` has a policy output over steps * batch
// rows (and, when `needs_actions`, replayed actions of the policy's action size).
void check_segment_input(const SegmentInput& input, bool needs_actions);

// The filter input for a segment: the policy's logits and, with action conditioning,
// log pi_L(a_t | s_t, o) of the replayed actions (recorded on `tape`).
OptionFilterInput<float> segment_filter_input(Tape& tape, const SegmentInput& input, bool action_conditioning,
                                              int max_switches);

}  // namespace ho2
