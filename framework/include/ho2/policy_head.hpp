#pragma once
// The PolicyHead interface: maps a batch of observation rows to the distributions
// that HO2, RHPO and MPO are built from.
//
// Per row it produces K Gaussian options pi_L(a | s, o) (diagonal), the logits of
// the high-level controller pi_C(o | s) and the logits of the terminations
// beta(s, o) (docs/algorithm.md, "The option policy"). A flat MPO policy is K = 1 with neither
// logits; a mixture (RHPO) has controller logits but no terminations (beta == 1:
// a fresh controller draw every step).
#include <cstdint>
#include <optional>
#include <span>

#include "ho2/ad/tape.hpp"
#include "ho2/env_spec.hpp"

namespace ho2 {

class ParameterSet;

struct PolicyOutput {
  int num_options = 1;  // K
  int action_size = 0;  // A
  Var mean;             // N x (K*A); option o owns columns [o*A, (o+1)*A)
  Var stddev;           // N x (K*A); strictly positive
  std::optional<Var> controller_logits;   // N x K; absent when K == 1
  std::optional<Var> termination_logits;  // N x K; absent when options do not persist
};

class PolicyHead {
 public:
  virtual ~PolicyHead() = default;

  // Records the forward pass of `observation` (N x spec.observation_size, all groups)
  // on `tape`. `task` holds the task index of each row (N entries) and selects the
  // per-task heads of multi-task policies.
  virtual PolicyOutput forward(Tape& tape, const Matrix& observation, std::span<const int> task) = 0;

  // Every learnable tensor, named; copying these between two instances built from
  // the same settings and EnvSpec makes them compute the same function.
  virtual ParameterSet& parameters() = 0;

  // Number of options K this head produces.
  virtual int num_options() const = 0;
};

}  // namespace ho2
