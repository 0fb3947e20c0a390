#include "template_inference.hpp"

#include <stdexcept>
#include <string>

#include "ho2/ad/ops.hpp"
#include "ho2/options/option_sampling.hpp"

namespace ho2 {

TemplateInference::TemplateInference(const Settings&) {}

Var TemplateInference::log_posterior(Tape& tape, const SegmentInput& input) {
  if (input.policy == nullptr) throw std::invalid_argument("template_inference: no policy output");
  const PolicyOutput& policy = *input.policy;
  const int rows = input.steps * input.batch;
  if (policy.mean.rows() != rows)
    throw std::invalid_argument("template_inference: the policy output has " + std::to_string(policy.mean.rows()) +
                                " rows, the segments " + std::to_string(rows));
  if (policy.controller_logits) return log_softmax(*policy.controller_logits, Axis::Cols);
  if (policy.num_options != 1)
    throw std::invalid_argument("template_inference: K > 1 options need controller logits");
  // K == 1: log alpha = log 1 = 0 on every row.
  return tape.constant_expr(Matrix::Zero(rows, 1));
}

int TemplateInference::act(OptionState& state, std::span<const float> controller_probs,
                           std::span<const float> termination_probs, Rng& rng) {
  return draw_option(state, controller_probs, termination_probs, rng);
}

}  // namespace ho2
