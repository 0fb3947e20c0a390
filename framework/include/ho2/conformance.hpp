#pragma once
// Conformance suites, one per plugin kind. Each runs a fixed list of named checks
// against instances made by a factory callback and reports every check, so that
// `ho2 conformance FILE` and ctest show exactly which promise a plugin breaks.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ho2/plugin_ptr.hpp"

namespace ho2 {

class Simulator;
class PolicyHead;
class InferenceEngine;
class Optimizer;
struct EnvSpec;

struct ConformanceCheck {
  std::string name;    // e.g. "determinism"
  bool passed = false;
  std::string detail;  // what was wrong, or a short summary of what was measured
};

struct ConformanceReport {
  std::string subject;  // "simulator pointmass (task=goto_targets)"
  std::vector<ConformanceCheck> checks;
  bool passed() const {
    for (const auto& c : checks)
      if (!c.passed) return false;
    return !checks.empty();
  }
};

// Simulator suite: spec consistency, bounds and clipping, wrong-size action
// rejection, determinism under reset(seed), reward-vector length, termination
// semantics, finite outputs under extreme random actions for `random_steps` steps,
// reset after termination, rendering (deterministic frames of every camera; unknown
// cameras and wrong buffers refused).
struct SimulatorConformanceOptions {
  int random_steps = 10000;
  std::uint64_t seed = 1;
  int determinism_steps = 300;       // steps compared bit-wise between two instances
  std::string subject = "simulator";  // copied into ConformanceReport::subject
};
ConformanceReport check_simulator(const std::function<PluginPtr<Simulator>()>& make,
                                  const SimulatorConformanceOptions& options = {});

// Optimizer suite: metric_info() declares at least one metric (metrics_declared),
// no name twice (metric_names_unique), each name a valid column name -- lowercase
// letters, digits and underscores, starting with a letter -- with a non-empty
// meaning (metric_names_valid); every step() returns exactly the declared names in
// the declared order, on every step (metrics_match_declaration), with finite values
// (metrics_finite); the step changes the online policy; save -> load into a fresh
// instance then the next step is identical; two instances with one seed step
// identically; a truncated state is rejected with SerializationError. The suite
// trains a small built-in option policy (linear heads; controller and terminations
// as configured) with exact forward inference on random segments that contain a
// termination and padding.
struct OptimizerContext;
struct OptimizerConformanceOptions {
  int num_options = 3;        // K of the built-in policy (1: flat)
  bool controller = true;     // pi_C logits (needed when num_options > 1)
  bool terminations = true;   // beta logits (false: a mixture)
  int steps = 3;              // T of each segment
  int batch = 4;              // B segments
  std::uint64_t seed = 1;
  std::string subject = "optimizer";  // copied into ConformanceReport::subject
};
ConformanceReport check_optimizer(const std::function<PluginPtr<Optimizer>(const OptimizerContext&)>& make,
                                  const OptimizerConformanceOptions& options = {});

// Policy head suite, on `env` with `rows` random observation rows (tasks r % tasks):
// output shapes, finite means, stddev > 0 and finite, controller/termination
// logits present exactly as num_options allows, determinism for a seed (and a
// different seed gives another network), a parameter copy making two instances
// compute identical outputs, a gradient reaching every parameter from a random
// linear loss, per-row task heads (each row of a batch equals that row alone with
// its task), and rejection of observations of the wrong width.
struct PolicyConformanceOptions {
  int rows = 6;
  std::uint64_t seed = 1;
  std::string subject = "policy";  // copied into ConformanceReport::subject
};
ConformanceReport check_policy_head(const std::function<PluginPtr<PolicyHead>(std::uint64_t seed)>& make,
                                    const EnvSpec& env, const PolicyConformanceOptions& options = {});
// A small EnvSpec for the policy suite: groups "proprio" (4) and "task" (2), two
// tasks, two actions in [-1, 1].
EnvSpec policy_conformance_env();

// Inference engine suite, on random policy outputs recorded on a tape for three
// policy kinds (options: controller + terminations; mixture: controller only;
// flat: K = 1): log_posterior is (T*B) x K, finite, every row normalised
// (logsumexp == 0), with finite gradients into the logits, and deterministic for
// a seed; act() returns options in range, follows a one-hot controller at the
// episode start, keeps an option that never terminates, updates the state, and
// is deterministic for a seed. An engine may reject the mixture or flat kind with
// std::invalid_argument (e.g. a switch limit a mixture cannot meet); the options
// kind must work.
struct InferenceConformanceOptions {
  int steps = 3;        // T
  int batch = 4;        // B
  int num_options = 3;  // K of the options and mixture kinds
  int action_size = 2;
  int act_steps = 200;
  std::uint64_t seed = 1;
  std::string subject = "inference";  // copied into ConformanceReport::subject
};
ConformanceReport check_inference_engine(const std::function<PluginPtr<InferenceEngine>()>& make,
                                         const InferenceConformanceOptions& options = {});

}  // namespace ho2
