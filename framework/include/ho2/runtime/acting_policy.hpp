#pragma once
// A policy as an actor runs it: one observation row in, an option and an action
// out. Owns its own PolicyHead instance (refreshed from the learner's parameters)
// and its own inference engine for the online option draw, and the observation
// scaling its parameters were trained with.
#include <cstdint>
#include <span>

#include "ho2/ad/tape.hpp"
#include "ho2/inference_engine.hpp"
#include "ho2/plugin_ptr.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/rng.hpp"
#include "ho2/runtime/observation_normalizer.hpp"

namespace ho2 {

class Experiment;
class ParameterSet;

// One observation as a simulator wrote it: the float groups and the camera images
// (EnvSpec::images, uint8; empty for a task without cameras).
struct ObservationView {
  ObservationView(std::span<const float> values, std::span<const std::uint8_t> pixels = {})
      : values(values), pixels(pixels) {}
  std::span<const float> values;
  std::span<const std::uint8_t> pixels;
};

class ActingPolicy {
 public:
  explicit ActingPolicy(const Experiment& experiment);

  struct Choice {
    int option = 0;
    float log_prob = 0;  // log pi_L(a_t | s_t, o_t) of the written action (Retrace needs it)
  };
  // Draws o_t given the state's previous option, then a_t ~ pi_L(. | s_t, o_t)
  // (the option's mean when `use_mean`). Writes `action`. The policy's input row is
  // the scaled float observation followed by the pixels / 255 (EnvSpec::input_size).
  Choice act(ObservationView observation, int task, OptionState& state, Rng& rng, bool use_mean,
             std::span<float> action);

  // Copies the learner's parameters and the observation scaling published with them.
  void copy_parameters(const ParameterSet& source, const ObservationScaling& scaling);
  PolicyHead& policy() { return *policy_; }

 private:
  PluginPtr<PolicyHead> policy_;
  PluginPtr<InferenceEngine> inference_;
  ObservationScaling scaling_;
  Tape tape_;
  Matrix observation_;
  std::vector<float> controller_probs_, termination_probs_;
};

}  // namespace ho2
