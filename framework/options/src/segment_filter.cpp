// Glue from SegmentInput to the option filter (see segment_filter.hpp).
#include "ho2/options/segment_filter.hpp"

#include <stdexcept>
#include <string>

#include "ho2/options/option_math.hpp"

namespace ho2 {

void check_segment_input(const SegmentInput& input, bool needs_actions) {
  if (input.policy == nullptr) throw std::invalid_argument("inference: segment has no policy output");
  if (input.steps < 1 || input.batch < 1)
    throw std::invalid_argument("inference: segment needs steps >= 1 and batch >= 1, got " +
                                std::to_string(input.steps) + " x " + std::to_string(input.batch));
  const int rows = input.steps * input.batch;
  const PolicyOutput& p = *input.policy;
  if (p.mean.rows() != rows)
    throw std::invalid_argument("inference: policy output has " + std::to_string(p.mean.rows()) + " rows, segment " +
                                std::to_string(input.steps) + " x " + std::to_string(input.batch) + " needs " +
                                std::to_string(rows));
  if (!needs_actions) return;
  if (input.actions == nullptr) throw std::invalid_argument("inference: action conditioning needs replayed actions");
  if (input.actions->rows() != rows || input.actions->cols() != p.action_size)
    throw std::invalid_argument("inference: actions are " + std::to_string(input.actions->rows()) + " x " +
                                std::to_string(input.actions->cols()) + ", expected " + std::to_string(rows) + " x " +
                                std::to_string(p.action_size));
}

OptionFilterInput<float> segment_filter_input(Tape& tape, const SegmentInput& input, bool action_conditioning,
                                              int max_switches) {
  check_segment_input(input, action_conditioning);
  OptionFilterInput<float> f;
  f.steps = input.steps;
  f.batch = input.batch;
  f.logits = option_logits(*input.policy);
  f.max_switches = max_switches;
  if (action_conditioning) f.log_likelihood = option_log_prob(*input.policy, tape.constant(*input.actions));
  return f;
}

}  // namespace ho2
