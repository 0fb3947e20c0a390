#pragma once
// The InferenceEngine interface: the posterior over options along replayed
// segments (learning) and the option draw while acting.
//
// Segments are time-major: row r = t * B + b holds step t of segment b.
#include <cstdint>
#include <span>

#include "ho2/ad/tape.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/rng.hpp"

namespace ho2 {

struct SegmentInput {
  int steps = 0;                            // T
  int batch = 0;                            // B
  const PolicyOutput* policy = nullptr;     // forward pass over the T*B rows
  const Matrix* actions = nullptr;          // T*B x A, the replayed actions a_t
  std::span<const int> executed_options;    // T*B, options the actor executed
  Rng* rng = nullptr;                       // for engines that sample
};

// The state an acting agent carries between steps.
struct OptionState {
  int option = -1;          // option of the previous step; -1 at episode start
  int switches = 0;         // switches in the current window (limited switches)
  int steps_in_window = 0;  // steps taken in the current window
};

class InferenceEngine {
 public:
  virtual ~InferenceEngine() = default;

  // log p(o_t | h_t) for every step: a T*B x K Var, each row normalised in
  // probability space, differentiable with respect to the policy outputs.
  virtual Var log_posterior(Tape& tape, const SegmentInput& input) = 0;

  // Draws the option for the current step given the previous one (in `state`,
  // updated in place). `controller_probs` and `termination_probs` are the K
  // probabilities of pi_C(. | s_t) and beta(s_t, .) for the current state; an
  // empty `termination_probs` means beta == 1.
  virtual int act(OptionState& state, std::span<const float> controller_probs,
                  std::span<const float> termination_probs, Rng& rng) = 0;
};

}  // namespace ho2
