#include "template_optimizer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "ho2/ad/distributions.hpp"
#include "ho2/ad/grad_clip.hpp"
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/policy_head.hpp"

namespace ho2 {

namespace {

// The metrics of every step, in this order: metric_info() and step() both read
// this table, so a name is written once.
struct MetricRow {
  const char* name;
  const char* meaning;
};
constexpr std::array<MetricRow, 3> kMetrics = {{
    {"weighted_nll", "the loss: -sum_r w_r log pi(a_r, o_r | s_r) over the valid steps"},
    {"weight_ess", "effective sample size 1 / sum_r w_r^2 of the step weights (1 .. valid steps)"},
    {"grad_norm", "global gradient norm of the policy before clipping"},
}};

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

  const double squares = weights_.cast<double>().squaredNorm();
  const std::array<double, kMetrics.size()> values = {tape_.value(loss)(0, 0), squares > 0.0 ? 1.0 / squares : 0.0,
                                                      grad_norm};
  Metrics metrics;
  for (std::size_t i = 0; i < kMetrics.size(); ++i) metrics.emplace_back(kMetrics[i].name, values[i]);
  return metrics;
}

std::vector<MetricInfo> TemplateOptimizer::metric_info() const {
  std::vector<MetricInfo> info;
  for (const MetricRow& m : kMetrics) info.push_back({m.name, m.meaning});
  return info;
}

void TemplateOptimizer::save(std::ostream& out) const { adam_.save(out); }

void TemplateOptimizer::load(std::istream& in) { adam_.load(in); }

}  // namespace ho2
