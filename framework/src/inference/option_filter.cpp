// The fused option filter (see option_filter.hpp). One node; the backward pass runs
// the recursion in reverse per segment. Joint states are (n, o), stored layer-major
// at column n * K + o; the unlimited case is the single layer n = 0 into which
// terminations also switch.
#include "ho2/inference/option_filter.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "ho2/ad/parallel.hpp"
#include "ho2/policy/log_space.hpp"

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
Layout layout_of(const detail::Node<T>& n) {
  const auto& i = n.index;
  return Layout{i[0], i[1], i[2], i[3], i[4] != 0, i[5] != 0, i[6] != 0, i[7] != 0};
}

// log sum_o exp(x[o] + y[o]).
template <class T>
T log_sum_exp_sum(const T* x, const T* y, int k) {
  T hi = detail::neg_inf<T>();
  for (int o = 0; o < k; ++o) hi = std::max(hi, x[o] + y[o]);
  if (hi == detail::neg_inf<T>()) return hi;
  T s = 0;
  for (int o = 0; o < k; ++o) s += std::exp(x[o] + y[o] - hi);
  return hi + std::log(s);
}

template <class T>
void option_filter_backward(BasicTape<T>& tape, int id) {
  detail::Node<T>& node = tape.node(id);
  const Layout L = layout_of(node);
  const int k = L.k, kl = L.k * L.layers, B = L.batch;
  const MatrixT<T>& A = node.aux;
  const MatrixT<T>& X = node.aux2;
  const MatrixT<T>& P = node.value;
  const MatrixT<T>& G = node.grad;
  const int lik_id = L.has_l ? node.inputs[static_cast<std::size_t>(int(L.has_c) + int(L.has_t))] : -1;
  const MatrixT<T>* lik = L.has_l ? &tape.value(lik_id) : nullptr;
  const Eigen::Index rows = A.rows();
  MatrixT<T> glc = MatrixT<T>::Zero(rows, k), glb = MatrixT<T>::Zero(rows, k), gl1b = MatrixT<T>::Zero(rows, k),
             gl = MatrixT<T>::Zero(rows, k);

  detail::parallel_rows(B, Eigen::Index(L.steps) * kl, [&](Eigen::Index begin, Eigen::Index count) {
    std::vector<T> ga(static_cast<std::size_t>(kl)), gc(static_cast<std::size_t>(kl)), c(static_cast<std::size_t>(kl)),
        gs(static_cast<std::size_t>(L.layers));
    for (Eigen::Index b = begin; b < begin + count; ++b) {
      std::fill(ga.begin(), ga.end(), T(0));
      for (int t = L.steps - 1; t >= 0; --t) {
        const Eigen::Index r = Eigen::Index(t) * B + b;
        // The output marginalises the switch count: P(o) = logsumexp_n A(n, o).
        if (L.layers == 1) {
          for (int o = 0; o < k; ++o) ga[o] += G(r, o);
        } else {
          for (int n = 0; n < L.layers; ++n)
            for (int o = 0; o < k; ++o) ga[n * k + o] += G(r, o) * detail::exp_ratio(A(r, n * k + o), P(r, o));
        }
        if (t == 0) {
          // alpha_0 = pi_C on layer 0; the other layers are constant -inf.
          for (int o = 0; o < k; ++o) glc(r, o) += ga[static_cast<std::size_t>(o)];
          break;
        }
        // A = U - logsumexp(U): dU = dA - softmax(U) * sum(dA).
        T sum_ga = 0;
        for (int j = 0; j < kl; ++j) sum_ga += ga[j];
        for (int j = 0; j < kl; ++j) ga[j] -= std::exp(A(r, j)) * sum_ga;
        const Eigen::Index rp = r - B;
        for (int n = 0; n < L.layers; ++n)
          for (int o = 0; o < k; ++o) c[n * k + o] = A(rp, n * k + o) + (lik ? (*lik)(rp, o) : T(0));
        std::fill(gc.begin(), gc.end(), T(0));
        std::fill(gs.begin(), gs.end(), T(0));
        const T z = X(r, L.z_col());
        for (int n = 0; n < L.layers; ++n) {
          const int src = L.source(n);
          for (int o = 0; o < k; ++o) {
            const int j = n * k + o;
            const T u = A(r, j) + z;
            // U = log_add_exp(stay, switch_in) with stay = c + log(1 - beta),
            // switch_in = log pi_C + S(src).
            const T g_stay = ga[j] * detail::exp_ratio(c[j] + X(r, 2 * k + o), u);
            gc[j] += g_stay;
            gl1b(r, o) += g_stay;
            if (src >= 0) {
              const T g_in = ga[j] * detail::exp_ratio(X(r, o) + X(r, L.s_col() + src), u);
              glc(r, o) += g_in;
              gs[src] += g_in;
            }
          }
        }
        // S(m) = logsumexp_o (c(m, o) + log beta(o)).
        for (int m = 0; m < L.layers; ++m) {
          if (gs[m] == T(0)) continue;
          const T sm = X(r, L.s_col() + m);
          for (int o = 0; o < k; ++o) {
            const T g = gs[m] * detail::exp_ratio(c[m * k + o] + X(r, k + o), sm);
            gc[m * k + o] += g;
            glb(r, o) += g;
          }
        }
        for (int n = 0; n < L.layers; ++n)
          for (int o = 0; o < k; ++o) gl(rp, o) += gc[n * k + o];
        std::swap(ga, gc);
      }
    }
  });

  detail::option_log_terms_backward<T>(tape, id, 0, L.has_c, L.has_t, X.middleCols(0, k), X.middleCols(k, k),
                                       X.middleCols(2 * k, k), glc, glb, gl1b);
  if (lik_id >= 0 && tape.node(lik_id).requires_grad) tape.grad_buffer(lik_id) += gl;
}

}  // namespace

template <class T>
BasicVar<T> option_filter(BasicTape<T>& tape, const OptionFilterInput<T>& in) {
  const int k = in.logits.num_options;
  if (in.steps < 1 || in.batch < 1)
    throw std::invalid_argument("option_filter: needs steps >= 1 and batch >= 1, got " + std::to_string(in.steps) +
                                " x " + std::to_string(in.batch));
  if (in.max_switches < -1) throw std::invalid_argument("option_filter: max_switches must be >= -1");
  const int rows = in.steps * in.batch;
  detail::check_option_logits(in.logits, rows);
  if (in.log_likelihood && (in.log_likelihood->rows() != rows || in.log_likelihood->cols() != k))
    throw std::invalid_argument("option_filter: log-likelihood must be " + std::to_string(rows) + " x " +
                                std::to_string(k));
  // One option: p(o_t = 0 | h_t) = 1 whatever the switches (and no gradient).
  if (k == 1) return tape.constant_expr(MatrixT<T>::Zero(rows, 1));
  const bool limited = in.max_switches >= 0;
  if (limited && !in.logits.termination && in.max_switches < in.steps - 1)
    throw std::invalid_argument("option_filter: a mixture switches every step; " + std::to_string(in.max_switches) +
                                " switches cannot cover " + std::to_string(in.steps) + " steps");
  std::vector<BasicVar<T>> inputs = detail::option_logit_inputs(in.logits);
  if (in.log_likelihood) inputs.push_back(*in.log_likelihood);
  for (const BasicVar<T>& v : inputs)
    if (v.tape != &tape) throw std::invalid_argument("option_filter: inputs live on another tape");

  detail::Node<T>& node = tape.push_node(&option_filter_backward<T>, std::span<const BasicVar<T>>(inputs));
  const int layers = limited ? in.max_switches + 1 : 1;
  node.index.assign({in.steps, in.batch, k, layers, limited ? 1 : 0, in.logits.controller ? 1 : 0,
                     in.logits.termination ? 1 : 0, in.log_likelihood ? 1 : 0});
  const Layout L = layout_of(node);
  const int kl = k * layers, B = in.batch;
  MatrixT<T>& A = node.aux;
  MatrixT<T>& X = node.aux2;
  A.resize(rows, kl);
  X.resize(rows, 3 * k + layers + 1);
  detail::option_log_terms<T>(in.logits, X.middleCols(0, k), X.middleCols(k, k), X.middleCols(2 * k, k));
  const MatrixT<T>* lik = in.log_likelihood ? &tape.value(*in.log_likelihood) : nullptr;
  node.value.resize(rows, k);
  MatrixT<T>& P = node.value;

  detail::parallel_rows(B, Eigen::Index(in.steps) * kl, [&](Eigen::Index begin, Eigen::Index count) {
    std::vector<T> c(static_cast<std::size_t>(kl));
    for (Eigen::Index b = begin; b < begin + count; ++b) {
      for (int t = 0; t < in.steps; ++t) {
        const Eigen::Index r = Eigen::Index(t) * B + b;
        if (t == 0) {
          A.row(r).setConstant(detail::neg_inf<T>());
          for (int o = 0; o < k; ++o) A(r, o) = X(r, o);
          X.row(r).segment(L.s_col(), layers).setConstant(detail::neg_inf<T>());
          X(r, L.z_col()) = T(0);
        } else {
          const Eigen::Index rp = r - B;
          for (int n = 0; n < layers; ++n)
            for (int o = 0; o < k; ++o) c[n * k + o] = A(rp, n * k + o) + (lik ? (*lik)(rp, o) : T(0));
          for (int m = 0; m < layers; ++m) X(r, L.s_col() + m) = log_sum_exp_sum(&c[m * k], &X(r, k), k);
          T hi = detail::neg_inf<T>();
          for (int n = 0; n < layers; ++n) {
            const int src = L.source(n);
            for (int o = 0; o < k; ++o) {
              const T stay = c[n * k + o] + X(r, 2 * k + o);
              const T in_ = src >= 0 ? X(r, o) + X(r, L.s_col() + src) : detail::neg_inf<T>();
              const T u = detail::log_add_exp(stay, in_);
              A(r, n * k + o) = u;
              hi = std::max(hi, u);
            }
          }
          T s = 0;
          for (int j = 0; j < kl; ++j) s += detail::exp_ratio(A(r, j), hi);
          const T z = hi + std::log(s);
          X(r, L.z_col()) = z;
          for (int j = 0; j < kl; ++j) A(r, j) -= z;
        }
        if (layers == 1) {  // nothing to marginalise
          for (int o = 0; o < k; ++o) P(r, o) = A(r, o);
          continue;
        }
        for (int o = 0; o < k; ++o) {
          T hi = detail::neg_inf<T>();
          for (int n = 0; n < layers; ++n) hi = std::max(hi, A(r, n * k + o));
          T s = 0;
          for (int n = 0; n < layers; ++n) s += detail::exp_ratio(A(r, n * k + o), hi);
          P(r, o) = hi == detail::neg_inf<T>() ? hi : hi + std::log(s);
        }
      }
    }
  });
  return tape.last();
}

template BasicVar<float> option_filter<float>(BasicTape<float>&, const OptionFilterInput<float>&);
template BasicVar<double> option_filter<double>(BasicTape<double>&, const OptionFilterInput<double>&);

}  // namespace ho2
