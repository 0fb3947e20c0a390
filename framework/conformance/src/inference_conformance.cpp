// The inference engine conformance suite (see conformance.hpp). Policy outputs are
// random tape parameters, so no policy plugin is involved.
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ho2/ad/ops.hpp"
#include "ho2/conformance.hpp"
#include "run_check.hpp"
#include "ho2/inference_engine.hpp"

namespace ho2 {
namespace {

using detail::run_check;

enum class Kind { Options, Mixture, Flat };

const char* kind_label(Kind k) {
  switch (k) {
    case Kind::Options:
      return "options";
    case Kind::Mixture:
      return "mixture";
    case Kind::Flat:
      return "flat";
  }
  return "?";
}

Matrix uniform(Rng& rng, int rows, int cols, float lo, float hi) {
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = lo + (hi - lo) * static_cast<float>(rng.uniform());
  return m;
}

// A random segment: policy parameters (so gradients can be read back), replayed
// actions and executed options.
struct RandomSegment {
  int k = 1, steps = 0, batch = 0, a = 0;
  Parameter mean, stddev, controller, termination;
  bool has_controller = false, has_termination = false;
  Matrix actions;
  std::vector<int> executed;

  RandomSegment(Kind kind, const InferenceConformanceOptions& o, std::uint64_t seed)
      : k(kind == Kind::Flat ? 1 : o.num_options), steps(o.steps), batch(o.batch), a(o.action_size) {
    Rng rng(seed);
    const int rows = steps * batch;
    mean = {"mean", uniform(rng, rows, k * a, -1, 1), {}};
    stddev = {"stddev", uniform(rng, rows, k * a, 0.2f, 1.0f), {}};
    has_controller = kind != Kind::Flat;
    has_termination = kind == Kind::Options;
    controller = {"controller", uniform(rng, rows, k, -2, 2), {}};
    termination = {"termination", uniform(rng, rows, k, -3, 3), {}};
    actions = uniform(rng, rows, a, -1, 1);
    for (int r = 0; r < rows; ++r) executed.push_back(static_cast<int>(rng.next() % static_cast<std::uint64_t>(k)));
  }

  PolicyOutput record(Tape& tape) {
    PolicyOutput p;
    p.num_options = k;
    p.action_size = a;
    p.mean = tape.param(mean);
    p.stddev = tape.param(stddev);
    if (has_controller) p.controller_logits = tape.param(controller);
    if (has_termination) p.termination_logits = tape.param(termination);
    return p;
  }
};

// log_posterior of a fresh engine on the segment, with the rng seeded by `seed`.
Matrix posterior(InferenceEngine& engine, RandomSegment& seg, std::uint64_t seed) {
  Tape tape;
  Rng rng(seed);
  const PolicyOutput out = seg.record(tape);
  const SegmentInput in{seg.steps, seg.batch, &out, &seg.actions, seg.executed, &rng};
  return tape.value(engine.log_posterior(tape, in));
}

std::string check_posterior(InferenceEngine& engine, RandomSegment& seg, std::uint64_t seed) {
  Tape tape;
  Rng rng(seed);
  const PolicyOutput out = seg.record(tape);
  const SegmentInput in{seg.steps, seg.batch, &out, &seg.actions, seg.executed, &rng};
  const Var post = engine.log_posterior(tape, in);
  const int rows = seg.steps * seg.batch;
  if (post.rows() != rows || post.cols() != seg.k)
    return "log_posterior is " + std::to_string(post.rows()) + " x " + std::to_string(post.cols()) + ", expected " +
           std::to_string(rows) + " x " + std::to_string(seg.k);
  const Matrix& v = tape.value(post);
  if (!v.allFinite()) return "log_posterior has non-finite entries";
  for (int r = 0; r < rows; ++r) {
    const double hi = v.row(r).maxCoeff();
    const double lse = hi + std::log((v.row(r).array() - float(hi)).exp().cast<double>().sum());
    if (std::abs(lse) > 1e-4) return "row " + std::to_string(r) + " has logsumexp " + std::to_string(lse) + ", not 0";
  }
  // A random linear loss: every logit's gradient must be finite.
  Rng wr(seed + 99);
  const Var loss = sum(post * tape.constant(uniform(wr, rows, seg.k, 0.5f, 1.5f)));
  tape.backward(loss);
  for (const Parameter* p : {&seg.mean, &seg.stddev, &seg.controller, &seg.termination})
    if (p->grad.size() > 0 && !p->grad.allFinite()) return "gradient into " + p->name + " is not finite";
  return {};
}

std::string check_act(const std::function<PluginPtr<InferenceEngine>()>& make, Kind kind,
                      const InferenceConformanceOptions& o) {
  const int k = kind == Kind::Flat ? 1 : o.num_options;
  PluginPtr<InferenceEngine> engine = make();
  Rng rng(o.seed + 5);
  std::vector<float> probs(static_cast<std::size_t>(k)), beta(kind == Kind::Options ? k : 0);
  // Random draws stay in range and the state follows the returned option.
  OptionState state;
  std::vector<int> first_run;
  for (int i = 0; i < o.act_steps; ++i) {
    float total = 0;
    for (float& p : probs) total += (p = 0.05f + static_cast<float>(rng.uniform()));
    for (float& p : probs) p /= total;
    for (float& b : beta) b = static_cast<float>(rng.uniform());
    const int opt = engine->act(state, probs, beta, rng);
    if (opt < 0 || opt >= k) return "act returned option " + std::to_string(opt) + " for K = " + std::to_string(k);
    if (state.option != opt) return "act did not record the option it returned in the state";
    first_run.push_back(opt);
  }
  // Determinism: the same seed and inputs give the same options.
  {
    PluginPtr<InferenceEngine> again = make();
    Rng rng2(o.seed + 5);
    OptionState s2;
    for (int i = 0; i < o.act_steps; ++i) {
      float total = 0;
      for (float& p : probs) total += (p = 0.05f + static_cast<float>(rng2.uniform()));
      for (float& p : probs) p /= total;
      for (float& b : beta) b = static_cast<float>(rng2.uniform());
      if (again->act(s2, probs, beta, rng2) != first_run[static_cast<std::size_t>(i)])
        return "act is not deterministic for a seed (step " + std::to_string(i) + ")";
    }
  }
  if (k == 1) return {};
  // Episode start follows a one-hot controller; an option that never terminates stays.
  const int target = k - 1;
  std::vector<float> one_hot(static_cast<std::size_t>(k), 0.f);
  one_hot[static_cast<std::size_t>(target)] = 1.f;
  OptionState start;
  if (int opt = make()->act(start, one_hot, beta, rng); opt != target)
    return "at the episode start act returned " + std::to_string(opt) + ", the controller is one-hot on " +
           std::to_string(target);
  if (kind == Kind::Options) {
    PluginPtr<InferenceEngine> e = make();
    std::vector<float> never(static_cast<std::size_t>(k), 0.f), other(static_cast<std::size_t>(k), 0.f);
    other[0] = 1.f;
    OptionState s;
    s.option = target;
    for (int i = 0; i < 20; ++i)
      if (int opt = e->act(s, other, never, rng); opt != target)
        return "an option with termination probability 0 switched to " + std::to_string(opt);
  }
  return {};
}

}  // namespace

ConformanceReport check_inference_engine(const std::function<PluginPtr<InferenceEngine>()>& make,
                                         const InferenceConformanceOptions& o) {
  ConformanceReport report;
  report.subject = o.subject;
  for (Kind kind : {Kind::Options, Kind::Mixture, Kind::Flat}) {
    const std::string tag = kind_label(kind);
    // A documented refusal of a policy kind the engine cannot serve is allowed,
    // except for options, the kind every engine exists for.
    bool rejected = false;
    report.checks.push_back(run_check(tag + ".posterior", [&]() -> std::string {
      RandomSegment seg(kind, o, o.seed);
      PluginPtr<InferenceEngine> engine = make();
      try {
        return check_posterior(*engine, seg, o.seed);
      } catch (const std::invalid_argument& e) {
        if (kind == Kind::Options) throw;
        rejected = true;
        return {};
      }
    }));
    if (rejected) {
      report.checks.back().detail = "engine rejects this policy kind (std::invalid_argument)";
      continue;
    }
    report.checks.push_back(run_check(tag + ".posterior_determinism", [&]() -> std::string {
      RandomSegment seg(kind, o, o.seed);
      PluginPtr<InferenceEngine> a = make(), b = make();
      if (posterior(*a, seg, o.seed + 1) != posterior(*b, seg, o.seed + 1))
        return "two engines with one seed gave different posteriors";
      if (posterior(*a, seg, o.seed + 1) != posterior(*a, seg, o.seed + 1))
        return "one engine gave different posteriors for the same seed";
      return {};
    }));
    report.checks.push_back(run_check(tag + ".act", [&] { return check_act(make, kind, o); }));
  }
  return report;
}

}  // namespace ho2
