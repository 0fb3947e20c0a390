// Fused tape ops of the option model (see option_math.hpp). Each is one node with a
// hand-written backward: the Gaussian log-density of every option for every sampled
// action, and the option transition pi_H evaluated stably in log space.
#include "ho2/options/option_math.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ho2/ad/ops.hpp"
#include "ho2/ad/parallel.hpp"
#include "ho2/options/log_space.hpp"

namespace ho2 {
namespace {

// ---- log pi_L(a | s, o) for all options and samples ----
// Scratch: aux = 1 / stddev (N x K*A), aux2 = sum_d log stddev (N x K).

template <class T>
void option_log_prob_backward(BasicTape<T>& tape, int id) {
  const TapeNode<T>& n = tape.node(id);
  const int mid = n.inputs[0], sid = n.inputs[1], aid = n.inputs[2];
  const int k = n.i0, samples = n.i1;
  const MatrixT<T>& mu = tape.value(mid);
  const MatrixT<T>& act = tape.value(aid);
  const MatrixT<T>& inv = n.aux;
  const Eigen::Index rows = mu.rows();
  const int a_size = static_cast<int>(act.cols());
  const bool gm = tape.node(mid).requires_grad, gs = tape.node(sid).requires_grad, ga = tape.node(aid).requires_grad;
  MatrixT<T>* gmu = gm ? &tape.grad_buffer(mid) : nullptr;
  MatrixT<T>* gsd = gs ? &tape.grad_buffer(sid) : nullptr;
  MatrixT<T>* gact = ga ? &tape.grad_buffer(aid) : nullptr;
  // Rows of one state never share a gradient row with another state: split by state.
  parallel_rows(rows, Eigen::Index(k) * a_size * samples, [&](Eigen::Index begin, Eigen::Index count) {
    for (Eigen::Index s = begin; s < begin + count; ++s)
      for (int j = 0; j < samples; ++j) {
        const Eigen::Index r = j * rows + s;
        for (int o = 0; o < k; ++o) {
          const T g = n.grad(r, o);
          if (g == T(0)) continue;
          for (int d = 0; d < a_size; ++d) {
            const int c = o * a_size + d;
            const T z = (act(r, d) - mu(s, c)) * inv(s, c);
            // d/dmu = z / sd, d/dsd = (z^2 - 1) / sd, d/da = -z / sd.
            const T zi = g * z * inv(s, c);
            if (gmu) (*gmu)(s, c) += zi;
            if (gsd) (*gsd)(s, c) += g * (z * z - T(1)) * inv(s, c);
            if (gact) (*gact)(r, d) -= zi;
          }
        }
      }
  });
}

}  // namespace

template <class T>
BasicVar<T> option_log_prob(BasicVar<T> mean, BasicVar<T> stddev, BasicVar<T> actions, int num_options) {
  BasicTape<T>& tape = *mean.tape;
  const int k = num_options;
  const int rows = mean.rows();
  if (k < 1 || actions.cols() < 1 || mean.cols() != k * actions.cols())
    throw std::invalid_argument("option_log_prob: mean is " + std::to_string(rows) + " x " +
                                std::to_string(mean.cols()) + ", expected K*A = " + std::to_string(k) + " * " +
                                std::to_string(actions.cols()) + " columns");
  if (stddev.rows() != rows || stddev.cols() != mean.cols())
    throw std::invalid_argument("option_log_prob: stddev and mean shapes differ");
  if (rows == 0 || actions.rows() % rows != 0)
    throw std::invalid_argument("option_log_prob: " + std::to_string(actions.rows()) +
                                " action rows are not a multiple of " + std::to_string(rows) + " states");
  const BasicVar<T> inputs[] = {mean, stddev, actions};
  TapeNode<T>& n = tape.push_node(&option_log_prob_backward<T>, std::span<const BasicVar<T>>(inputs));
  const int samples = actions.rows() / rows;
  const int a_size = actions.cols();
  n.i0 = k;
  n.i1 = samples;
  const MatrixT<T>& mu = tape.value(mean.id);
  const MatrixT<T>& sd = tape.value(stddev.id);
  const MatrixT<T>& act = tape.value(actions.id);
  n.aux = sd.cwiseInverse();
  n.aux2.resize(rows, k);
  for (int s = 0; s < rows; ++s)
    for (int o = 0; o < k; ++o) n.aux2(s, o) = sd.row(s).segment(o * a_size, a_size).array().log().sum();
  n.value.resize(actions.rows(), k);
  const T half_log_2pi = T(0.5) * std::log(T(2) * std::numbers::pi_v<T>);
  const T norm = T(a_size) * half_log_2pi;
  parallel_rows(rows, Eigen::Index(k) * a_size * samples, [&](Eigen::Index begin, Eigen::Index count) {
    for (Eigen::Index s = begin; s < begin + count; ++s)
      for (int j = 0; j < samples; ++j) {
        const Eigen::Index r = j * rows + s;
        for (int o = 0; o < k; ++o) {
          T q = 0;
          for (int d = 0; d < a_size; ++d) {
            const int c = o * a_size + d;
            const T z = (act(r, d) - mu(s, c)) * n.aux(s, c);
            q += z * z;
          }
          n.value(r, o) = T(-0.5) * q - n.aux2(s, o) - norm;
        }
      }
  });
  return tape.last();
}

Var option_log_prob(const PolicyOutput& policy, Var actions) {
  return option_log_prob(policy.mean, policy.stddev, actions, policy.num_options);
}

template <class T>
BasicVar<T> controller_log_prob(BasicTape<T>& tape, const OptionLogits<T>& logits, int rows) {
  check_option_logits(logits, rows);
  if (!logits.controller) return tape.constant_expr(MatrixT<T>::Zero(rows, 1));
  return log_softmax(*logits.controller, Axis::Cols);
}

template <class T>
BasicVar<T> log_termination(BasicVar<T> termination_logits) {
  return log_sigmoid(termination_logits);
}

template <class T>
BasicVar<T> log_continuation(BasicVar<T> termination_logits) {
  return log_sigmoid(-termination_logits);
}

namespace {

// ---- log pi_H ----
// Scratch: aux = [log pi_C | log beta | log(1 - beta)] (rows x 3K);
// index = {has_controller, has_termination}; index2 = previous options (transition_from).

// log pi_H(. | s, p) into out[0..k): the Eq. of option_math.hpp in log space.
template <class T>
void transition_row(const T* lc, const T* lb, const T* l1b, int p, int k, T* out) {
  if (p < 0) {
    for (int o = 0; o < k; ++o) out[o] = lc[o];
    return;
  }
  for (int o = 0; o < k; ++o) out[o] = lb[p] + lc[o];
  out[p] = log_space::log_add_exp(l1b[p], lb[p] + lc[p]);
}

// Adds the gradient of transition_row (value in out, upstream g) to glc, glb, gl1b.
template <class T>
void transition_row_backward(const T* lc, const T* lb, const T* l1b, int p, int k, const T* out, const T* g, T* glc,
                             T* glb, T* gl1b) {
  if (p < 0) {
    for (int o = 0; o < k; ++o) glc[o] += g[o];
    return;
  }
  for (int o = 0; o < k; ++o) {
    if (o == p) continue;
    glc[o] += g[o];
    glb[p] += g[o];
  }
  const T stay = log_space::exp_ratio(l1b[p], out[p]);
  const T switch_in = log_space::exp_ratio(lb[p] + lc[p], out[p]);
  gl1b[p] += g[p] * stay;
  glb[p] += g[p] * switch_in;
  glc[p] += g[p] * switch_in;
}

template <class T>
struct TransitionScratch {
  int k;
  RowBlock<T> lc, lb, l1b;
  explicit TransitionScratch(MatrixT<T>& aux, int k_)
      : k(k_), lc(aux.middleCols(0, k_)), lb(aux.middleCols(k_, k_)), l1b(aux.middleCols(2 * k_, k_)) {}
};

template <class T>
void transition_backward(BasicTape<T>& tape, int id, bool all_pairs) {
  TapeNode<T>& n = tape.node(id);
  const bool has_c = n.index[0] != 0, has_t = n.index[1] != 0;
  const int k = static_cast<int>(n.aux.cols() / 3);
  const Eigen::Index rows = n.aux.rows();
  TransitionScratch<T> s(n.aux, k);
  MatrixT<T> glc = MatrixT<T>::Zero(rows, k), glb = MatrixT<T>::Zero(rows, k), gl1b = MatrixT<T>::Zero(rows, k);
  for (Eigen::Index r = 0; r < rows; ++r) {
    if (all_pairs) {
      for (int p = 0; p < k; ++p)
        transition_row_backward(&s.lc(r, 0), &s.lb(r, 0), &s.l1b(r, 0), p, k, &n.value(r, p * k), &n.grad(r, p * k),
                                &glc(r, 0), &glb(r, 0), &gl1b(r, 0));
    } else {
      transition_row_backward(&s.lc(r, 0), &s.lb(r, 0), &s.l1b(r, 0), n.index2[static_cast<std::size_t>(r)], k,
                              &n.value(r, 0), &n.grad(r, 0), &glc(r, 0), &glb(r, 0), &gl1b(r, 0));
    }
  }
  option_log_terms_backward<T>(tape, id, 0, has_c, has_t, s.lc, s.lb, s.l1b, glc, glb, gl1b);
}

template <class T>
void log_transition_backward(BasicTape<T>& tape, int id) {
  transition_backward(tape, id, true);
}
template <class T>
void log_transition_from_backward(BasicTape<T>& tape, int id) {
  transition_backward(tape, id, false);
}

// Records a transition node: validates, pushes, fills the log terms.
template <class T>
TapeNode<T>& push_transition(BasicTape<T>& tape, const OptionLogits<T>& logits, int rows,
                                 BackwardFn<T> fn) {
  check_option_logits(logits, rows);
  const std::vector<BasicVar<T>> inputs = option_logit_inputs(logits);
  for (const BasicVar<T>& v : inputs)
    if (v.tape != &tape) throw std::invalid_argument("log_transition: logits live on another tape");
  TapeNode<T>& n = tape.push_node(fn, std::span<const BasicVar<T>>(inputs));
  const int k = logits.num_options;
  n.index.assign({logits.controller ? 1 : 0, logits.termination ? 1 : 0});
  n.aux.resize(rows, 3 * k);
  TransitionScratch<T> s(n.aux, k);
  option_log_terms(logits, s.lc, s.lb, s.l1b);
  return n;
}

}  // namespace

template <class T>
BasicVar<T> log_transition(BasicTape<T>& tape, const OptionLogits<T>& logits, int rows) {
  TapeNode<T>& n = push_transition(tape, logits, rows, &log_transition_backward<T>);
  const int k = logits.num_options;
  TransitionScratch<T> s(n.aux, k);
  n.value.resize(rows, k * k);
  for (int r = 0; r < rows; ++r)
    for (int p = 0; p < k; ++p) transition_row(&s.lc(r, 0), &s.lb(r, 0), &s.l1b(r, 0), p, k, &n.value(r, p * k));
  return tape.last();
}

template <class T>
BasicVar<T> log_transition_from(BasicTape<T>& tape, const OptionLogits<T>& logits, std::span<const int> previous) {
  const int rows = static_cast<int>(previous.size());
  const int k = logits.num_options;
  for (int p : previous)
    if (p < -1 || p >= k)
      throw std::invalid_argument("log_transition_from: previous option " + std::to_string(p) + " outside [-1, " +
                                  std::to_string(k) + ")");
  TapeNode<T>& n = push_transition(tape, logits, rows, &log_transition_from_backward<T>);
  n.index2.assign(previous.begin(), previous.end());
  TransitionScratch<T> s(n.aux, k);
  n.value.resize(rows, k);
  for (int r = 0; r < rows; ++r)
    transition_row(&s.lc(r, 0), &s.lb(r, 0), &s.l1b(r, 0), previous[static_cast<std::size_t>(r)], k, &n.value(r, 0));
  return tape.last();
}

#define HO2_INSTANTIATE_OPTION_MATH(T)                                                     \
  template BasicVar<T> option_log_prob<T>(BasicVar<T>, BasicVar<T>, BasicVar<T>, int);     \
  template BasicVar<T> controller_log_prob<T>(BasicTape<T>&, const OptionLogits<T>&, int); \
  template BasicVar<T> log_termination<T>(BasicVar<T>);                                    \
  template BasicVar<T> log_continuation<T>(BasicVar<T>);                                   \
  template BasicVar<T> log_transition<T>(BasicTape<T>&, const OptionLogits<T>&, int);      \
  template BasicVar<T> log_transition_from<T>(BasicTape<T>&, const OptionLogits<T>&, std::span<const int>);
HO2_INSTANTIATE_OPTION_MATH(float)
HO2_INSTANTIATE_OPTION_MATH(double)
#undef HO2_INSTANTIATE_OPTION_MATH

}  // namespace ho2
