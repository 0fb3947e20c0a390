// The policy head conformance suite (see conformance.hpp).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ho2/ad/ops.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/conformance.hpp"
#include "run_check.hpp"
#include "ho2/env_spec.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/rng.hpp"

namespace ho2 {
namespace {

using detail::run_check;

Matrix uniform(Rng& rng, int rows, int cols, float lo, float hi) {
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = lo + (hi - lo) * static_cast<float>(rng.uniform());
  return m;
}

// Values of one forward pass, side by side: [mean | stddev | controller | termination].
Matrix outputs(PolicyHead& head, const Matrix& obs, std::span<const int> task) {
  Tape tape;
  const PolicyOutput p = head.forward(tape, obs, task);
  std::vector<Var> parts = {p.mean, p.stddev};
  if (p.controller_logits) parts.push_back(*p.controller_logits);
  if (p.termination_logits) parts.push_back(*p.termination_logits);
  return tape.value(concat_cols(parts));
}

std::string check_shapes(PolicyHead& head, const EnvSpec& env, const Matrix& obs, std::span<const int> task) {
  Tape tape;
  const PolicyOutput p = head.forward(tape, obs, task);
  const int n = static_cast<int>(obs.rows()), k = head.num_options(), a = env.action_size;
  if (p.num_options != k) return "PolicyOutput::num_options " + std::to_string(p.num_options) + " != num_options()";
  if (p.action_size != a) return "PolicyOutput::action_size " + std::to_string(p.action_size) + " != the env's";
  for (const auto& [v, what] : {std::pair{p.mean, "mean"}, std::pair{p.stddev, "stddev"}})
    if (v.rows() != n || v.cols() != k * a)
      return std::string(what) + " is " + std::to_string(v.rows()) + " x " + std::to_string(v.cols()) + ", expected " +
             std::to_string(n) + " x " + std::to_string(k * a);
  for (const auto& [v, what] :
       {std::pair{p.controller_logits, "controller"}, std::pair{p.termination_logits, "termination"}})
    if (v && (v->rows() != n || v->cols() != k)) return std::string(what) + " logits are not N x K";
  return {};
}

std::string check_values(PolicyHead& head, const Matrix& obs, std::span<const int> task) {
  Tape tape;
  const PolicyOutput p = head.forward(tape, obs, task);
  if (!tape.value(p.mean).allFinite()) return "mean is not finite";
  const Matrix& sd = tape.value(p.stddev);
  if (!sd.allFinite() || !(sd.array() > 0.f).all()) return "stddev is not finite and positive";
  if (p.controller_logits && !tape.value(*p.controller_logits).allFinite()) return "controller logits not finite";
  if (p.termination_logits && !tape.value(*p.termination_logits).allFinite()) return "termination logits not finite";
  return {};
}

std::string check_logit_presence(PolicyHead& head, const Matrix& obs, std::span<const int> task) {
  Tape tape;
  const PolicyOutput p = head.forward(tape, obs, task);
  const int k = head.num_options();
  if (k < 1) return "num_options() is " + std::to_string(k);
  if (k == 1 && (p.controller_logits || p.termination_logits)) return "K == 1 but the head outputs option logits";
  if (k > 1 && !p.controller_logits) return "K = " + std::to_string(k) + " but no controller logits";
  return {};
}

std::string check_gradients(PolicyHead& head, const Matrix& obs, std::span<const int> task, std::uint64_t seed) {
  ParameterSet& params = head.parameters();
  if (params.size() == 0) return "the head has no parameters";
  params.zero_grad();
  Tape tape;
  const PolicyOutput p = head.forward(tape, obs, task);
  Rng rng(seed);
  auto term = [&](Var v) { return sum(v * tape.constant(uniform(rng, v.rows(), v.cols(), -1.f, 1.f))); };
  Var loss = term(p.mean) + term(p.stddev);
  if (p.controller_logits) loss = loss + term(*p.controller_logits);
  if (p.termination_logits) loss = loss + term(*p.termination_logits);
  tape.backward(loss);
  for (const Parameter& q : params) {
    if (q.grad.rows() != q.value.rows() || q.grad.cols() != q.value.cols())
      return "parameter '" + q.name + "' has a gradient of the wrong shape";
    if (!q.grad.allFinite()) return "parameter '" + q.name + "' has a non-finite gradient";
    if (q.grad.isZero(0.f)) return "no gradient reaches parameter '" + q.name + "'";
  }
  return {};
}

std::string check_per_row_tasks(PolicyHead& head, const Matrix& obs, std::span<const int> task) {
  const Matrix batch = outputs(head, obs, task);
  for (Eigen::Index r = 0; r < obs.rows(); ++r) {
    const Matrix row = obs.row(r);
    const int t = task[static_cast<std::size_t>(r)];
    const Matrix alone = outputs(head, row, std::span<const int>(&t, 1));
    const float err = (alone.row(0) - batch.row(r)).cwiseAbs().maxCoeff();
    const float size = 1.f + batch.row(r).cwiseAbs().maxCoeff();
    if (!(err <= 1e-4f * size))
      return "row " + std::to_string(r) + " (task " + std::to_string(t) + ") differs from the same row alone by " +
             std::to_string(err);
  }
  return {};
}

}  // namespace

EnvSpec policy_conformance_env() {
  EnvSpec env;
  env.groups = {{"proprio", 0, 4}, {"task", 4, 2}};
  env.observation_size = 6;
  env.action_size = 2;
  env.action_low = {-1.f, -1.f};
  env.action_high = {1.f, 1.f};
  env.task_names = {"first", "second"};
  env.max_episode_steps = 100;
  env.control_dt = 0.05;
  return env;
}

ConformanceReport check_policy_head(const std::function<PluginPtr<PolicyHead>(std::uint64_t seed)>& make,
                                    const EnvSpec& env, const PolicyConformanceOptions& o) {
  ConformanceReport report;
  report.subject = o.subject;
  Rng rng(o.seed + 17);
  const Matrix obs = uniform(rng, o.rows, env.observation_size, -2.f, 2.f);
  std::vector<int> task(static_cast<std::size_t>(o.rows));
  for (int r = 0; r < o.rows; ++r) task[static_cast<std::size_t>(r)] = r % std::max(1, env.num_tasks());

  PluginPtr<PolicyHead> head;
  report.checks.push_back(run_check("construct", [&]() -> std::string {
    head = make(o.seed);
    return head ? std::string() : "the factory returned no head";
  }));
  if (!head) return report;
  report.checks.push_back(run_check("output_shapes", [&] { return check_shapes(*head, env, obs, task); }));
  report.checks.push_back(run_check("finite_positive_stddev", [&] { return check_values(*head, obs, task); }));
  report.checks.push_back(run_check("logit_presence", [&] { return check_logit_presence(*head, obs, task); }));
  report.checks.push_back(run_check("determinism", [&]() -> std::string {
    PluginPtr<PolicyHead> twin = make(o.seed);
    if (outputs(*head, obs, task) != outputs(*twin, obs, task)) return "two heads with one seed differ";
    if (outputs(*head, obs, task) != outputs(*head, obs, task)) return "one head gave two different outputs";
    if (outputs(*make(o.seed + 1), obs, task) == outputs(*head, obs, task)) return "another seed gave the same head";
    return {};
  }));
  report.checks.push_back(run_check("parameter_copy", [&]() -> std::string {
    PluginPtr<PolicyHead> other = make(o.seed + 1);
    other->parameters().copy_from(head->parameters());
    if (outputs(*other, obs, task) != outputs(*head, obs, task)) return "copied parameters compute another function";
    return {};
  }));
  report.checks.push_back(
      run_check("gradient_reaches_parameters", [&] { return check_gradients(*head, obs, task, o.seed + 3); }));
  report.checks.push_back(run_check("per_row_tasks", [&] { return check_per_row_tasks(*head, obs, task); }));
  report.checks.push_back(run_check("rejects_wrong_width", [&]() -> std::string {
    Tape tape;
    const Matrix wrong = Matrix::Zero(2, env.observation_size + 1);
    try {
      head->forward(tape, wrong, std::span<const int>(task.data(), 2));
    } catch (const std::invalid_argument&) {
      return {};
    }
    return "an observation of the wrong width was accepted";
  }));
  return report;
}

}  // namespace ho2
