#pragma once
// The filtered option posterior alpha_t(o) = p(o_t | h_t) over replayed segments
// (docs/algorithm.md, "Inference"), as one fused, differentiable tape op shared by the forward
// and limited-switches engines.
//
//   alpha_0(o) = pi_C(o | s_0)
//   alpha_t(o) ∝ sum_{o'} pi_H(o | s_t, o') pi_L(a_{t-1} | s_{t-1}, o') alpha_{t-1}(o')
//
// pi_H = (1 - beta) [o == o'] + beta pi_C is a rank-one update of the identity, so
// the sum costs O(K) per step instead of O(K^2): the mass that stays on o plus
// pi_C(o) times the total terminating mass. With a switch limit (HO2 paper, Eq. 17, C.3)
// the latent is (o, n): staying keeps n, a termination (then a pi_C draw, even of the
// same option) moves n to n + 1, and n > max_switches has probability 0; the result
// marginalises n. Everything runs in log space with log-sum-exp.
#include <optional>

#include "ho2/ad/tape.hpp"
#include "ho2/options/option_logits.hpp"

namespace ho2 {

template <class T>
struct OptionFilterInput {
  int steps = 0;                              // T
  int batch = 0;                              // B; rows are time-major, r = t * B + b
  OptionLogits<T> logits;                     // T*B x K each (absent: see OptionLogits)
  std::optional<BasicVar<T>> log_likelihood;  // T*B x K: log pi_L(a_t | s_t, o); absent:
                                              // no action conditioning (paper, A.4)
  int max_switches = -1;                      // -1: unlimited; else N_max >= 0 (Eq. 17)
};

// log alpha_t(o): T*B x K, every row normalised (logsumexp == 0). Gradients reach
// the controller and termination logits and the log-likelihoods of steps 0..T-2.
// K == 1 gives a constant zero column. Throws std::invalid_argument on inconsistent
// shapes, and when a mixture (K > 1, beta == 1: a switch every step) is limited to
// fewer than T - 1 switches, which leaves no possible option sequence.
template <class T>
BasicVar<T> option_filter(BasicTape<T>& tape, const OptionFilterInput<T>& input);

}  // namespace ho2
