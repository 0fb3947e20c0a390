// The fused option filter (see option_filter.hpp). One node; the backward pass runs
// the recursion in reverse per segment. Joint states are (n, o), stored layer-major
// at column n * K + o; the unlimited case is the single layer n = 0 into which
// terminations also switch.
#include "ho2/options/option_filter.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "ho2/ad/parallel.hpp"
#include "ho2/options/log_space.hpp"

namespace ho2 {
namespace {

// Node data: index = {T, B, K, L, limited, has_controller, has_termination, has_likelihood};
// aux = log alpha over joint states (T*B x L*K);
// aux2 = [log pi_C | log beta | log(1 - beta) | S (terminating mass per layer) | Z] (T*B x 3K + L + 1).
struct Layout {
  int steps, batch, k, layers;
  bool limited, has_c, has_t, has_l;
  int s_col() const { return 3 * k; }
  int z_col() const { return 3 * k + layers; }
  // The layer a termination into layer n comes from (-1: none).
  int source(int n) const { return limited ? n - 1 : n; }
};

template <class T>
Layout layout_of(const TapeNode<T>& n) {
  const auto& i = n.index;
  return Layout{i[0], i[1], i[2], i[3], i[4] != 0, i[5] != 0, i[6] != 0, i[7] != 0};
}

// log sum_o exp(x[o] + y[o]).
template <class T>
T log_sum_exp_sum(const T* x, const T* y, int k) {
  T hi = log_space::neg_inf<T>();
  for (int o = 0; o < k; ++o) hi = std::max(hi, x[o] + y[o]);
  if (hi == log_space::neg_inf<T>()) return hi;
  T s = 0;
  for (int o = 0; o < k; ++o) s += std::exp(x[o] + y[o] - hi);
  return hi + std::log(s);
}

// What the backward pass reads: the node's forward state and the output gradient.
template <class T>
struct FilterState {
  const Layout& L;
  const MatrixT<T>& A;    // log alpha over joint states
  const MatrixT<T>& X;    // [log pi_C | log beta | log(1 - beta) | S | Z]
  const MatrixT<T>& P;    // the output, log p(o_t | h_t)
  const MatrixT<T>& G;    // d loss / d P
  const MatrixT<T>* lik;  // log-likelihoods of the executed actions, or nullptr
  T lik_at(Eigen::Index r, int o) const { return lik ? (*lik)(r, o) : T(0); }
};

// What it writes: the gradients of the log terms and of the log-likelihoods.
template <class T>
struct FilterGrads {
  MatrixT<T> lc, lb, l1b, lik;
};

// Per-thread vectors over joint states (ga: d/d alpha of the current row, gc: of the
// previous one, c: the previous row's alpha times the likelihood) and layers (gs: d/dS).
template <class T>
struct FilterScratch {
  std::vector<T> ga, gc, c, gs;
  explicit FilterScratch(const Layout& L)
      : ga(std::size_t(L.k * L.layers)), gc(ga.size()), c(ga.size()), gs(std::size_t(L.layers)) {}
};

// Adds row r's output gradient into ga: P(o) = logsumexp_n A(n, o) marginalises the
// switch count.
template <class T>
void add_output_grad(const FilterState<T>& s, Eigen::Index r, std::vector<T>& ga) {
  const int k = s.L.k;
  if (s.L.layers == 1) {
    for (int o = 0; o < k; ++o) ga[o] += s.G(r, o);
    return;
  }
  for (int n = 0; n < s.L.layers; ++n)
    for (int o = 0; o < k; ++o) ga[n * k + o] += s.G(r, o) * log_space::exp_ratio(s.A(r, n * k + o), s.P(r, o));
}

// One step t > 0 of the recursion in reverse: from w.ga = d/d A(r) to the log terms'
// gradients at row r and d/d A(r - B) in w.gc.
template <class T>
void step_backward(const FilterState<T>& s, Eigen::Index r, FilterScratch<T>& w, FilterGrads<T>& g) {
  const Layout& L = s.L;
  const int k = L.k, kl = L.k * L.layers;
  // A = U - logsumexp(U): dU = dA - softmax(U) * sum(dA).
  T sum_ga = 0;
  for (int j = 0; j < kl; ++j) sum_ga += w.ga[j];
  for (int j = 0; j < kl; ++j) w.ga[j] -= std::exp(s.A(r, j)) * sum_ga;
  const Eigen::Index rp = r - L.batch;
  for (int n = 0; n < L.layers; ++n)
    for (int o = 0; o < k; ++o) w.c[n * k + o] = s.A(rp, n * k + o) + s.lik_at(rp, o);
  std::fill(w.gc.begin(), w.gc.end(), T(0));
  std::fill(w.gs.begin(), w.gs.end(), T(0));
  const T z = s.X(r, L.z_col());
  for (int n = 0; n < L.layers; ++n) {
    const int src = L.source(n);
    for (int o = 0; o < k; ++o) {
      const int j = n * k + o;
      const T u = s.A(r, j) + z;
      // U = log_add_exp(stay, switch_in) with stay = c + log(1 - beta),
      // switch_in = log pi_C + S(src).
      const T g_stay = w.ga[j] * log_space::exp_ratio(w.c[j] + s.X(r, 2 * k + o), u);
      w.gc[j] += g_stay;
      g.l1b(r, o) += g_stay;
      if (src >= 0) {
        const T g_in = w.ga[j] * log_space::exp_ratio(s.X(r, o) + s.X(r, L.s_col() + src), u);
        g.lc(r, o) += g_in;
        w.gs[src] += g_in;
      }
    }
  }
  // S(m) = logsumexp_o (c(m, o) + log beta(o)).
  for (int m = 0; m < L.layers; ++m) {
    if (w.gs[m] == T(0)) continue;
    const T sm = s.X(r, L.s_col() + m);
    for (int o = 0; o < k; ++o) {
      const T grad = w.gs[m] * log_space::exp_ratio(w.c[m * k + o] + s.X(r, k + o), sm);
      w.gc[m * k + o] += grad;
      g.lb(r, o) += grad;
    }
  }
  for (int n = 0; n < L.layers; ++n)
    for (int o = 0; o < k; ++o) g.lik(rp, o) += w.gc[n * k + o];
}

// The reverse recursion along segment b, from its last step to alpha_0 = pi_C.
template <class T>
void segment_backward(const FilterState<T>& s, Eigen::Index b, FilterScratch<T>& w, FilterGrads<T>& g) {
  std::fill(w.ga.begin(), w.ga.end(), T(0));
  for (int t = s.L.steps - 1; t >= 0; --t) {
    const Eigen::Index r = Eigen::Index(t) * s.L.batch + b;
    add_output_grad(s, r, w.ga);
    if (t == 0) {  // alpha_0 = pi_C on layer 0; the other layers are constant -inf
      for (int o = 0; o < s.L.k; ++o) g.lc(r, o) += w.ga[static_cast<std::size_t>(o)];
      return;
    }
    step_backward(s, r, w, g);
    std::swap(w.ga, w.gc);
  }
}

template <class T>
void option_filter_backward(BasicTape<T>& tape, int id) {
  TapeNode<T>& node = tape.node(id);
  const Layout L = layout_of(node);
  const int k = L.k;
  const int lik_id = L.has_l ? node.inputs[static_cast<std::size_t>(int(L.has_c) + int(L.has_t))] : -1;
  const FilterState<T> state{L, node.aux, node.aux2, node.value, node.grad, L.has_l ? &tape.value(lik_id) : nullptr};
  const Eigen::Index rows = node.aux.rows();
  FilterGrads<T> g{MatrixT<T>::Zero(rows, k), MatrixT<T>::Zero(rows, k), MatrixT<T>::Zero(rows, k),
                   MatrixT<T>::Zero(rows, k)};
  parallel_rows(L.batch, Eigen::Index(L.steps) * k * L.layers, [&](Eigen::Index begin, Eigen::Index count) {
    FilterScratch<T> w(L);
    for (Eigen::Index b = begin; b < begin + count; ++b) segment_backward(state, b, w, g);
  });
  const MatrixT<T>& X = node.aux2;
  option_log_terms_backward<T>(tape, id, 0, L.has_c, L.has_t, X.middleCols(0, k), X.middleCols(k, k),
                               X.middleCols(2 * k, k), g.lc, g.lb, g.l1b);
  if (lik_id >= 0 && tape.node(lik_id).requires_grad) tape.grad_buffer(lik_id) += g.lik;
}

// Row r = b at t = 0: alpha_0 = pi_C on layer 0, no switch mass yet.
template <class T>
void first_step(const Layout& L, MatrixT<T>& A, MatrixT<T>& X, Eigen::Index r) {
  A.row(r).setConstant(log_space::neg_inf<T>());
  for (int o = 0; o < L.k; ++o) A(r, o) = X(r, o);
  X.row(r).segment(L.s_col(), L.layers).setConstant(log_space::neg_inf<T>());
  X(r, L.z_col()) = T(0);
}

// Row r at t > 0 from row r - B (Eq. 4): the terminating mass S per layer, the joint
// U = log_add_exp(stay, switch in), normalised by Z. c is scratch over joint states.
template <class T>
void forward_step(const Layout& L, MatrixT<T>& A, MatrixT<T>& X, const MatrixT<T>* lik, Eigen::Index r,
                  std::vector<T>& c) {
  const int k = L.k, kl = L.k * L.layers;
  const Eigen::Index rp = r - L.batch;
  for (int n = 0; n < L.layers; ++n)
    for (int o = 0; o < k; ++o) c[n * k + o] = A(rp, n * k + o) + (lik ? (*lik)(rp, o) : T(0));
  for (int m = 0; m < L.layers; ++m) X(r, L.s_col() + m) = log_sum_exp_sum(&c[m * k], &X(r, k), k);
  T hi = log_space::neg_inf<T>();
  for (int n = 0; n < L.layers; ++n) {
    const int src = L.source(n);
    for (int o = 0; o < k; ++o) {
      const T stay = c[n * k + o] + X(r, 2 * k + o);
      const T in = src >= 0 ? X(r, o) + X(r, L.s_col() + src) : log_space::neg_inf<T>();
      const T u = log_space::log_add_exp(stay, in);
      A(r, n * k + o) = u;
      hi = std::max(hi, u);
    }
  }
  T s = 0;
  for (int j = 0; j < kl; ++j) s += log_space::exp_ratio(A(r, j), hi);
  const T z = hi + std::log(s);
  X(r, L.z_col()) = z;
  for (int j = 0; j < kl; ++j) A(r, j) -= z;
}

// The output row: the switch count marginalised, P(o) = logsumexp_n A(n, o).
template <class T>
void marginalise(const Layout& L, const MatrixT<T>& A, MatrixT<T>& P, Eigen::Index r) {
  const int k = L.k;
  for (int o = 0; o < k; ++o) {
    T hi = log_space::neg_inf<T>();
    for (int n = 0; n < L.layers; ++n) hi = std::max(hi, A(r, n * k + o));
    T s = 0;
    for (int n = 0; n < L.layers; ++n) s += log_space::exp_ratio(A(r, n * k + o), hi);
    P(r, o) = hi == log_space::neg_inf<T>() ? hi : hi + std::log(s);
  }
}

template <class T>
void check_filter_input(const OptionFilterInput<T>& in) {
  if (in.steps < 1 || in.batch < 1)
    throw std::invalid_argument("option_filter: needs steps >= 1 and batch >= 1, got " + std::to_string(in.steps) +
                                " x " + std::to_string(in.batch));
  if (in.max_switches < -1) throw std::invalid_argument("option_filter: max_switches must be >= -1");
  const int rows = in.steps * in.batch, k = in.logits.num_options;
  check_option_logits(in.logits, rows);
  if (in.log_likelihood && (in.log_likelihood->rows() != rows || in.log_likelihood->cols() != k))
    throw std::invalid_argument("option_filter: log-likelihood must be " + std::to_string(rows) + " x " +
                                std::to_string(k));
}

}  // namespace

template <class T>
BasicVar<T> option_filter(BasicTape<T>& tape, const OptionFilterInput<T>& in) {
  check_filter_input(in);
  const int k = in.logits.num_options, rows = in.steps * in.batch;
  // One option: p(o_t = 0 | h_t) = 1 whatever the switches (and no gradient).
  if (k == 1) return tape.constant_expr(MatrixT<T>::Zero(rows, 1));
  const bool limited = in.max_switches >= 0;
  if (limited && !in.logits.termination && in.max_switches < in.steps - 1)
    throw std::invalid_argument("option_filter: a mixture switches every step; " + std::to_string(in.max_switches) +
                                " switches cannot cover " + std::to_string(in.steps) + " steps");
  std::vector<BasicVar<T>> inputs = option_logit_inputs(in.logits);
  if (in.log_likelihood) inputs.push_back(*in.log_likelihood);
  for (const BasicVar<T>& v : inputs)
    if (v.tape != &tape) throw std::invalid_argument("option_filter: inputs live on another tape");

  TapeNode<T>& node = tape.push_node(&option_filter_backward<T>, std::span<const BasicVar<T>>(inputs));
  const int layers = limited ? in.max_switches + 1 : 1;
  node.index.assign({in.steps, in.batch, k, layers, limited ? 1 : 0, in.logits.controller ? 1 : 0,
                     in.logits.termination ? 1 : 0, in.log_likelihood ? 1 : 0});
  const Layout L = layout_of(node);
  MatrixT<T>& A = node.aux;
  MatrixT<T>& X = node.aux2;
  A.resize(rows, k * layers);
  X.resize(rows, 3 * k + layers + 1);
  option_log_terms<T>(in.logits, X.middleCols(0, k), X.middleCols(k, k), X.middleCols(2 * k, k));
  const MatrixT<T>* lik = in.log_likelihood ? &tape.value(*in.log_likelihood) : nullptr;
  node.value.resize(rows, k);
  MatrixT<T>& P = node.value;
  parallel_rows(in.batch, Eigen::Index(in.steps) * k * layers, [&](Eigen::Index begin, Eigen::Index count) {
    std::vector<T> c(static_cast<std::size_t>(k * layers));
    for (Eigen::Index b = begin; b < begin + count; ++b) {
      for (int t = 0; t < in.steps; ++t) {
        const Eigen::Index r = Eigen::Index(t) * in.batch + b;
        if (t == 0) first_step(L, A, X, r);
        else forward_step(L, A, X, lik, r, c);
        if (layers == 1) P.row(r) = A.row(r);  // nothing to marginalise
        else marginalise(L, A, P, r);
      }
    }
  });
  return tape.last();
}

template BasicVar<float> option_filter<float>(BasicTape<float>&, const OptionFilterInput<float>&);
template BasicVar<double> option_filter<double>(BasicTape<double>&, const OptionFilterInput<double>&);

}  // namespace ho2
