#pragma once
// Log-probabilities of the option model (docs/algorithm.md, "The option policy"), as tape ops
// templated on the scalar (float for learning, double for exact tests).
//
//   log pi_L(a | s, o)            option_log_prob      (N_s sampled actions per row too)
//   log pi_C(o | s)               controller_log_prob
//   log beta, log(1 - beta)       log_termination / log_continuation (stable log-sigmoid)
//   log pi_H(o_t | s_t, o_{t-1})  log_transition (all K x K) / log_transition_from (one row)
//
// with pi_H(o | s, o') = (1 - beta(s, o')) [o == o'] + beta(s, o') pi_C(o | s), evaluated
// in log space: off the diagonal log beta(o') + log pi_C(o), on it
// log_add_exp(log(1 - beta(o)), log beta(o) + log pi_C(o)). A mixture (no termination
// logits) has beta == 1, so pi_H == pi_C; K == 1 has no logits at all and pi_H == 1.
#include <span>

#include "ho2/ad/tape.hpp"
#include "ho2/options/option_logits.hpp"
#include "ho2/policy_head.hpp"

namespace ho2 {

// log pi_L(a | s, o) of diagonal Gaussians for every option: mean and stddev are
// N x (K*A) (option o owns columns [o*A, (o+1)*A)), actions are (N_s*N) x A with
// N_s >= 1 samples per row stored sample-major (row j*N + n is sample j of state n).
// Returns (N_s*N) x K in the same row order. Gradients reach mean, stddev and actions.
// Mean and stddev may come from different networks (decoupled MPO updates).
template <class T>
BasicVar<T> option_log_prob(BasicVar<T> mean, BasicVar<T> stddev, BasicVar<T> actions, int num_options);

// The same for a float policy's forward pass.
Var option_log_prob(const PolicyOutput& policy, Var actions);

// log pi_C(o | s): rows x K; a zero column when K == 1 (no controller).
template <class T>
BasicVar<T> controller_log_prob(BasicTape<T>& tape, const OptionLogits<T>& logits, int rows);

// log beta(s, o) = log_sigmoid(logits), elementwise.
template <class T>
BasicVar<T> log_termination(BasicVar<T> termination_logits);

// log(1 - beta(s, o)) = log_sigmoid(-logits), elementwise.
template <class T>
BasicVar<T> log_continuation(BasicVar<T> termination_logits);

// log pi_H(o | s, o') for every pair: rows x (K*K), entry (r, o' * K + o). Each block of
// K columns is a normalised distribution over o.
template <class T>
BasicVar<T> log_transition(BasicTape<T>& tape, const OptionLogits<T>& logits, int rows);

// log pi_H(o | s_r, previous[r]) for each row r: rows x K. previous[r] == -1 (episode or
// segment start) gives log pi_C(o | s_r) (o_0 ~ pi_C).
template <class T>
BasicVar<T> log_transition_from(BasicTape<T>& tape, const OptionLogits<T>& logits, std::span<const int> previous);

}  // namespace ho2
