// The Optimizer conformance suite (declared in ho2/conformance.hpp).
#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ho2/ad/modules.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/conformance.hpp"
#include "run_check.hpp"
#include "ho2/options/option_filter.hpp"
#include "ho2/options/option_sampling.hpp"
#include "ho2/options/segment_filter.hpp"
#include "ho2/inference_engine.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/policy_head.hpp"

namespace ho2 {
namespace {

using detail::run_check;

// Two tasks, a "task" observation group, two action dimensions.
EnvSpec conformance_env() {
  EnvSpec env;
  env.groups = {{"proprio", 0, 3}, {"task", 3, 2}};
  env.observation_size = 5;
  env.action_size = 2;
  env.action_low = {-1.0f, -1.0f};
  env.action_high = {1.0f, 1.0f};
  env.task_names = {"reach", "hold"};
  env.max_episode_steps = 100;
  env.control_dt = 0.05;
  return env;
}

// Linear Gaussian options with optional controller and termination heads.
class LinearOptionPolicy final : public PolicyHead {
 public:
  LinearOptionPolicy(const EnvSpec& env, const OptimizerConformanceOptions& o, std::uint64_t seed)
      : rng_(seed),
        k_(o.num_options),
        mean_(params_, "mean", env.observation_size, o.num_options * env.action_size, rng_),
        stddev_(params_, "stddev", env.observation_size, o.num_options * env.action_size, rng_) {
    if (o.controller) controller_.emplace(params_, "controller", env.observation_size, o.num_options, rng_);
    if (o.terminations) termination_.emplace(params_, "termination", env.observation_size, o.num_options, rng_);
  }
  PolicyOutput forward(Tape& tape, const Matrix& observation, std::span<const int>) override {
    const Var x = tape.constant(observation);
    PolicyOutput out;
    out.num_options = k_;
    out.action_size = mean_.weight().value.cols() / k_;
    out.mean = mean_(x);
    out.stddev = softplus(stddev_(x)) + 0.1f;
    if (controller_) out.controller_logits = (*controller_)(x);
    if (termination_) out.termination_logits = (*termination_)(x);
    return out;
  }
  ParameterSet& parameters() override { return params_; }
  int num_options() const override { return k_; }

 private:
  ParameterSet params_;
  Rng rng_;
  int k_;
  Linear mean_;
  Linear stddev_;
  std::optional<Linear> controller_;
  std::optional<Linear> termination_;
};

// The exact filtered posterior (ho2/options/option_filter.hpp).
class ForwardInference final : public InferenceEngine {
 public:
  Var log_posterior(Tape& tape, const SegmentInput& input) override {
    return option_filter(tape, segment_filter_input(tape, input, true, -1));
  }
  int act(OptionState& state, std::span<const float> controller, std::span<const float> termination,
          Rng& rng) override {
    return draw_option(state, controller, termination, rng);
  }
};

// Random segments; segment 0 terminates at step 1 and is padded after it, segment
// 1 (when there is one) is truncated at step 0.
SegmentBatch conformance_batch(const EnvSpec& env, const OptimizerConformanceOptions& o, std::uint64_t seed) {
  Rng rng(seed);
  const int T = o.steps, B = o.batch, R = T * B;
  SegmentBatch b;
  b.steps = T;
  b.batch = B;
  b.observations.resize((T + 1) * B, env.observation_size);
  for (Eigen::Index i = 0; i < b.observations.size(); ++i) b.observations.data()[i] = static_cast<float>(rng.normal());
  b.actions.resize(R, env.action_size);
  for (Eigen::Index i = 0; i < b.actions.size(); ++i) b.actions.data()[i] = static_cast<float>(rng.uniform() * 2 - 1);
  b.rewards.resize(R, env.num_tasks());
  for (Eigen::Index i = 0; i < b.rewards.size(); ++i) b.rewards.data()[i] = static_cast<float>(rng.uniform());
  b.options.resize(static_cast<std::size_t>(R));
  for (int& op : b.options) op = static_cast<int>(rng.next() % static_cast<std::uint64_t>(o.num_options));
  b.discounts.assign(static_cast<std::size_t>(R), 1.0f);
  b.valid.assign(static_cast<std::size_t>(R), 1.0f);
  if (T > 1) {
    b.discounts[static_cast<std::size_t>(B)] = 0.0f;
    for (int t = 2; t < T; ++t) b.valid[static_cast<std::size_t>(t * B)] = 0.0f;
  }
  if (B > 1)
    for (int t = 1; t < T; ++t) b.valid[static_cast<std::size_t>(t * B + 1)] = 0.0f;
  b.tasks.resize(static_cast<std::size_t>(B));
  for (int i = 0; i < B; ++i) b.tasks[static_cast<std::size_t>(i)] = i % env.num_tasks();
  b.behaviour_log_probs.assign(static_cast<std::size_t>(R), -1.0f);
  return b;
}

// Policy, target, inference and the optimizer under test, with one seed.
struct Learner {
  EnvSpec env;
  LinearOptionPolicy policy;
  LinearOptionPolicy target;
  ForwardInference inference;
  PluginPtr<Optimizer> optimizer;

  Learner(const std::function<PluginPtr<Optimizer>(const OptimizerContext&)>& make,
          const OptimizerConformanceOptions& o)
      : env(conformance_env()), policy(env, o, o.seed), target(env, o, o.seed + 1) {
    OptimizerContext context;
    context.env = &env;
    context.policy = &policy;
    context.target_policy = &target;
    context.inference = &inference;
    context.seed = o.seed;
    optimizer = make(context);
    if (!optimizer) throw std::runtime_error("the factory returned no optimizer");
  }
};

std::vector<Matrix> snapshot(ParameterSet& params) {
  std::vector<Matrix> out;
  for (const Parameter& p : params) out.push_back(p.value);
  return out;
}

void restore(ParameterSet& params, const std::vector<Matrix>& values) {
  std::size_t i = 0;
  for (Parameter& p : params) p.value = values[i++];
}

bool same(const std::vector<Matrix>& a, const std::vector<Matrix>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].rows() != b[i].rows() || a[i].cols() != b[i].cols() || a[i] != b[i]) return false;
  return true;
}

bool same(const Metrics& a, const Metrics& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].first != b[i].first || !(a[i].second == b[i].second || (std::isnan(a[i].second) && std::isnan(b[i].second))))
      return false;
  return true;
}

// A metrics.csv column name: lowercase letters, digits and underscores, starting
// with a letter.
bool valid_column_name(const std::string& name) {
  if (name.empty() || name.front() < 'a' || name.front() > 'z') return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

// "" when `m` has exactly the declared names in the declared order.
std::string check_names(const Metrics& m, const std::vector<MetricInfo>& declared) {
  if (m.size() != declared.size())
    return "returned " + std::to_string(m.size()) + " metrics, metric_info() declares " + std::to_string(declared.size());
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m[i].first != declared[i].name)
      return "metric " + std::to_string(i) + " is '" + m[i].first + "', declared '" + declared[i].name + "'";
  return {};
}

// The batches every metrics check steps through, in order.
std::vector<const SegmentBatch*> metric_steps(const SegmentBatch& first, const SegmentBatch& second) {
  return {&first, &second, &first, &second};
}

}  // namespace

ConformanceReport check_optimizer(const std::function<PluginPtr<Optimizer>(const OptimizerContext&)>& make,
                                  const OptimizerConformanceOptions& options) {
  ConformanceReport report;
  report.subject = options.subject;
  const EnvSpec env = conformance_env();
  const SegmentBatch first = conformance_batch(env, options, options.seed + 10);
  const SegmentBatch second = conformance_batch(env, options, options.seed + 11);

  report.checks.push_back(run_check("metrics_declared", [&]() -> std::string {
    Learner l(make, options);
    return l.optimizer->metric_info().empty() ? "metric_info() declares no metric" : "";
  }));

  report.checks.push_back(run_check("metric_names_unique", [&]() -> std::string {
    Learner l(make, options);
    const std::vector<MetricInfo> declared = l.optimizer->metric_info();
    for (std::size_t i = 0; i < declared.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (declared[i].name == declared[j].name)
          return "'" + declared[i].name + "' is declared twice (metrics " + std::to_string(j) + " and " +
                 std::to_string(i) + ")";
    return "";
  }));

  report.checks.push_back(run_check("metric_names_valid", [&]() -> std::string {
    Learner l(make, options);
    for (const MetricInfo& info : l.optimizer->metric_info()) {
      if (!valid_column_name(info.name))
        return "'" + info.name + "' is no column name (lowercase letters, digits, underscores; a letter first)";
      if (info.meaning.empty()) return "'" + info.name + "' has no meaning";
    }
    return "";
  }));

  report.checks.push_back(run_check("metrics_match_declaration", [&]() -> std::string {
    Learner l(make, options);
    const std::vector<MetricInfo> declared = l.optimizer->metric_info();
    int step = 0;
    for (const SegmentBatch* batch : metric_steps(first, second)) {
      ++step;
      if (const std::string problem = check_names(l.optimizer->step(*batch), declared); !problem.empty())
        return "step " + std::to_string(step) + ": " + problem;
    }
    const std::vector<MetricInfo> after = l.optimizer->metric_info();
    const bool unchanged = std::equal(declared.begin(), declared.end(), after.begin(), after.end(),
                                      [](const MetricInfo& a, const MetricInfo& b) { return a.name == b.name; });
    return unchanged ? "" : "metric_info() changed after " + std::to_string(step) + " steps";
  }));

  report.checks.push_back(run_check("metrics_finite", [&]() -> std::string {
    Learner l(make, options);
    int step = 0;
    for (const SegmentBatch* batch : metric_steps(first, second)) {
      ++step;
      for (const auto& [name, value] : l.optimizer->step(*batch))
        if (!std::isfinite(value)) return "step " + std::to_string(step) + ": metric '" + name + "' is not finite";
    }
    return "";
  }));

  report.checks.push_back(run_check("policy_changes", [&]() -> std::string {
    Learner l(make, options);
    const std::vector<Matrix> before = snapshot(l.policy.parameters());
    l.optimizer->step(first);
    return same(before, snapshot(l.policy.parameters())) ? "the online policy's parameters did not change" : "";
  }));

  report.checks.push_back(run_check("determinism", [&]() -> std::string {
    Learner a(make, options), b(make, options);
    for (const SegmentBatch* batch : {&first, &second, &first})
      if (!same(a.optimizer->step(*batch), b.optimizer->step(*batch))) return "two instances with one seed differ in their metrics";
    return same(snapshot(a.policy.parameters()), snapshot(b.policy.parameters()))
               ? ""
               : "two instances with one seed leave different policies";
  }));

  report.checks.push_back(run_check("save_load", [&]() -> std::string {
    Learner a(make, options);
    a.optimizer->step(first);
    std::stringstream state;
    a.optimizer->save(state);
    const std::vector<Matrix> policy = snapshot(a.policy.parameters());
    const Metrics expect = a.optimizer->step(second);
    // A fresh instance with another seed: everything must come from the stream.
    OptimizerConformanceOptions other = options;
    other.seed = options.seed + 100;
    Learner b(make, other);
    restore(b.policy.parameters(), policy);
    b.optimizer->load(state);
    if (!same(expect, b.optimizer->step(second))) return "the step after load differs from the step after save";
    return same(snapshot(a.policy.parameters()), snapshot(b.policy.parameters()))
               ? ""
               : "the policy after the resumed step differs";
  }));

  report.checks.push_back(run_check("load_rejects_truncated", [&]() -> std::string {
    Learner a(make, options);
    a.optimizer->step(first);
    std::stringstream state;
    a.optimizer->save(state);
    const std::string bytes = state.str();
    for (std::size_t keep : {std::size_t(0), bytes.size() / 2, bytes.size() - 1}) {
      std::stringstream cut(bytes.substr(0, keep));
      try {
        a.optimizer->load(cut);
        return "a stream cut to " + std::to_string(keep) + " of " + std::to_string(bytes.size()) + " bytes was accepted";
      } catch (const SerializationError&) {
      }
    }
    return "";
  }));
  return report;
}

}  // namespace ho2
