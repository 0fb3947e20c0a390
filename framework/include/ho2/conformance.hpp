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
// reset after termination.
struct SimulatorConformanceOptions {
  int random_steps = 10000;
  std::uint64_t seed = 1;
};
ConformanceReport check_simulator(const std::function<PluginPtr<Simulator>()>& make,
                                  const SimulatorConformanceOptions& options = {});

}  // namespace ho2
