#pragma once
// The high-level half of an option policy as the fused option ops consume it: the
// controller logits (pi_C) and the termination logits (beta) of N rows, either of
// which may be absent (docs/algorithm.md, "The option policy").
//   no controller logits  -> K == 1 (log pi_C == 0)
//   no termination logits -> beta == 1: a fresh controller draw every step (RHPO)
#include <optional>
#include <vector>

#include "ho2/ad/tape.hpp"
#include "ho2/policy_head.hpp"

namespace ho2 {

template <class T>
struct OptionLogits {
  int num_options = 1;                     // K
  std::optional<BasicVar<T>> controller;   // N x K logits of pi_C(o | s)
  std::optional<BasicVar<T>> termination;  // N x K logits of beta(s, o)
};

// The logits of a float policy forward pass.
inline OptionLogits<float> option_logits(const PolicyOutput& p) {
  return OptionLogits<float>{p.num_options, p.controller_logits, p.termination_logits};
}

// Helpers for fused option ops (option_math, the option filter, an engine's own op).

// A rows x cols window of a row-major matrix (e.g. a column block of node scratch).
template <class T>
using RowBlock = Eigen::Ref<MatrixT<T>, 0, Eigen::OuterStride<>>;
template <class T>
using ConstRowBlock = Eigen::Ref<const MatrixT<T>, 0, Eigen::OuterStride<>>;

// Checks the logits against `rows` x K; throws std::invalid_argument when they do not
// fit (or a K > 1 policy has no controller logits).
template <class T>
void check_option_logits(const OptionLogits<T>& logits, int rows);

// Per-row log pi_C, log beta and log(1 - beta), read from the logits' values into
// three preallocated rows x K blocks (a mixture gets lb = 0, l1b = -inf).
template <class T>
void option_log_terms(const OptionLogits<T>& logits, RowBlock<T> lc, RowBlock<T> lb, RowBlock<T> l1b);

// Tape ids of the present logits, in the order fused option ops list them as inputs.
template <class T>
std::vector<BasicVar<T>> option_logit_inputs(const OptionLogits<T>& logits);

// Back-propagates d/d(log pi_C), d/d(log beta), d/d(log(1 - beta)) (rows x K each)
// into the logits, which are inputs [first, first + present) of node `id`.
// `has_controller`/`has_termination` say which logits the node recorded.
template <class T>
void option_log_terms_backward(BasicTape<T>& tape, int id, int first, bool has_controller, bool has_termination,
                               ConstRowBlock<T> lc, ConstRowBlock<T> lb, ConstRowBlock<T> l1b, const MatrixT<T>& glc,
                               const MatrixT<T>& glb, const MatrixT<T>& gl1b);

}  // namespace ho2
