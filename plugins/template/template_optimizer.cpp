#include "template_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ho2/ad/distributions.hpp"
#include "ho2/ad/grad_clip.hpp"
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/conformance.hpp"
#include "ho2/policy_head.hpp"

namespace ho2 {

namespace {

// The runtime and the conformance suite expect every name of kOptimizerMetricNames,
// in that order; an optimizer reports 0 for the ones it has no quantity for.
Metrics zero_metrics() {
  Metrics m;
  for (const char* name : kOptimizerMetricNames) m.emplace_back(name, 0.0);
  return m;
}

void set_metric(Metrics& m, const char* name, double value) {
  for (auto& [key, v] : m)
    if (key == name) v = value;
}

ParameterSet& policy_parameters(const OptimizerContext& context) {
  if (context.policy == nullptr || context.target_policy == nullptr)
    throw std::invalid_argument("template_optimizer: the context needs a policy and a target policy");
  return context.policy->parameters();
}

}  // namespace

TemplateOptimizer::TemplateOptimizer(const Settings& settings, const OptimizerContext& context)
    : context_(context),
      temperature_(settings.get_float("temperature")),
      max_grad_norm_(settings.get_float("max_grad_norm")),
      adam_(policy_parameters(context), AdamOptions{settings.get_float("learning_rate")}) {}

void TemplateOptimizer::compute_weights(const SegmentBatch& batch) {
  const int rows = batch.steps * batch.batch;
  weights_.resize(rows, 1);
  double best = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < rows; ++r)
    if (batch.valid[static_cast<std::size_t>(r)] > 0.f) best = std::max(best, double{batch.rewards(r, row_tasks_[r])});
  double total = 0.0;
  for (int r = 0; r < rows; ++r) {
    const bool valid = batch.valid[static_cast<std::size_t>(r)] > 0.f;
    // Shifted by the best reward: exp never overflows, the largest weight is 1.
    const double w = valid ? std::exp((batch.rewards(r, row_tasks_[r]) - best) / temperature_) : 0.0;
    weights_(r, 0) = static_cast<float>(w);
    total += w;
  }
  if (total > 0.0) weights_ /= static_cast<float>(total);
}

Metrics TemplateOptimizer::step(const SegmentBatch& batch) {
  const int T = batch.steps, B = batch.batch, rows = T * B;
  if (rows <= 0 || batch.observations.rows() != (T + 1) * B || batch.actions.rows() != rows ||
      batch.rewards.rows() != rows || batch.options.size() != static_cast<std::size_t>(rows) ||
      batch.valid.size() != static_cast<std::size_t>(rows) || batch.tasks.size() != static_cast<std::size_t>(B))
    throw std::invalid_argument("template_optimizer: the segment batch has inconsistent sizes");
  observations_ = batch.observations.topRows(rows);
  row_tasks_.resize(static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) row_tasks_[static_cast<std::size_t>(r)] = batch.tasks[static_cast<std::size_t>(r % B)];
  compute_weights(batch);

  PolicyHead& policy = *context_.policy;
  ParameterSet& params = policy.parameters();
  params.zero_grad();
  tape_.clear();
  const PolicyOutput out = policy.forward(tape_, observations_, row_tasks_);
  const int k = out.num_options, a = out.action_size;

  // log pi_L(a_r | s_r, o) of every option side by side, then the executed option's.
  const Var actions = tape_.constant(batch.actions);
  std::vector<Var> per_option;
  for (int o = 0; o < k; ++o)
    per_option.push_back(DiagGaussian{slice_cols(out.mean, o * a, a), slice_cols(out.stddev, o * a, a)}.log_prob(actions));
  Var log_likelihood = k == 1 ? per_option[0] : gather_entries(concat_cols(per_option), batch.options);
  if (out.controller_logits) log_likelihood = log_likelihood + Categorical(*out.controller_logits).log_prob(batch.options);
  const Var loss = -sum(tape_.constant(weights_) * log_likelihood);
  tape_.backward(loss);
  const double grad_norm = clip_grad_norm(params, max_grad_norm_);
  adam_.step();
  context_.target_policy->parameters().copy_from(params);

  Metrics metrics = zero_metrics();
  set_metric(metrics, "policy_loss", tape_.value(loss)(0, 0));
  set_metric(metrics, "temperature", temperature_);
  set_metric(metrics, "grad_norm_policy", grad_norm);
  // Diagnostics of the policy before the update, averaged over the valid steps.
  double valid_rows = 0.0, entropy = 0.0, termination = 0.0;
  const Matrix controller_entropy =
      out.controller_logits ? tape_.value(Categorical(*out.controller_logits).entropy()) : Matrix();
  for (int r = 0; r < rows; ++r) {
    if (batch.valid[static_cast<std::size_t>(r)] <= 0.f) continue;
    valid_rows += 1.0;
    if (out.controller_logits) entropy += controller_entropy(r, 0);
    if (out.termination_logits) {
      const float logit = tape_.value(*out.termination_logits)(r, batch.options[static_cast<std::size_t>(r)]);
      termination += 1.0 / (1.0 + std::exp(-double{logit}));
    }
  }
  if (valid_rows > 0.0) {
    set_metric(metrics, "option_entropy", entropy / valid_rows);
    set_metric(metrics, "termination_rate", termination / valid_rows);
  }
  return metrics;
}

void TemplateOptimizer::save(std::ostream& out) const { adam_.save(out); }

void TemplateOptimizer::load(std::istream& in) { adam_.load(in); }

}  // namespace ho2
