// Shared forward/backward pieces of the fused option ops: turning controller and
// termination logits into log pi_C, log beta, log(1 - beta) and back-propagating.
#include "ho2/options/option_logits.hpp"

#include <stdexcept>
#include <string>

#include "ho2/options/log_space.hpp"

namespace ho2 {

template <class T>
void check_option_logits(const OptionLogits<T>& logits, int rows) {
  const int k = logits.num_options;
  if (k < 1) throw std::invalid_argument("option logits: num_options must be >= 1");
  if (!logits.controller && k > 1)
    throw std::invalid_argument("option logits: K = " + std::to_string(k) + " needs controller logits");
  auto check = [&](const std::optional<BasicVar<T>>& v, const char* what) {
    if (v && (v->rows() != rows || v->cols() != k))
      throw std::invalid_argument(std::string("option logits: ") + what + " logits are " + std::to_string(v->rows()) +
                                  " x " + std::to_string(v->cols()) + ", expected " + std::to_string(rows) + " x " +
                                  std::to_string(k));
  };
  check(logits.controller, "controller");
  check(logits.termination, "termination");
  if (logits.controller && logits.termination && logits.controller->tape != logits.termination->tape)
    throw std::invalid_argument("option logits: controller and termination logits live on different tapes");
}

template <class T>
void option_log_terms(const OptionLogits<T>& logits, RowBlock<T> lc, RowBlock<T> lb, RowBlock<T> l1b) {
  const int k = logits.num_options;
  const Eigen::Index rows = lc.rows();
  if (logits.controller) {
    const MatrixT<T>& x = logits.controller->tape->value(*logits.controller);
    for (Eigen::Index r = 0; r < rows; ++r) log_space::log_softmax_row(&x(r, 0), &lc(r, 0), k);
  } else {
    lc.setZero();
  }
  if (logits.termination) {
    const MatrixT<T>& x = logits.termination->tape->value(*logits.termination);
    for (Eigen::Index r = 0; r < rows; ++r)
      for (int o = 0; o < k; ++o) {
        lb(r, o) = log_space::log_sigmoid(x(r, o));
        l1b(r, o) = log_space::log_sigmoid(-x(r, o));
      }
  } else {
    lb.setZero();
    l1b.setConstant(log_space::neg_inf<T>());
  }
}

template <class T>
std::vector<BasicVar<T>> option_logit_inputs(const OptionLogits<T>& logits) {
  std::vector<BasicVar<T>> inputs;
  if (logits.controller) inputs.push_back(*logits.controller);
  if (logits.termination) inputs.push_back(*logits.termination);
  return inputs;
}

template <class T>
void option_log_terms_backward(BasicTape<T>& tape, int id, int first, bool has_controller, bool has_termination,
                               ConstRowBlock<T> lc, ConstRowBlock<T> lb, ConstRowBlock<T> l1b, const MatrixT<T>& glc,
                               const MatrixT<T>& glb, const MatrixT<T>& gl1b) {
  const TapeNode<T>& n = tape.node(id);
  const Eigen::Index rows = lc.rows();
  const int k = static_cast<int>(lc.cols());
  int input = first;
  if (has_controller) {
    const int cid = n.inputs[static_cast<std::size_t>(input++)];
    if (tape.node(cid).requires_grad) {
      MatrixT<T>& g = tape.grad_buffer(cid);
      for (Eigen::Index r = 0; r < rows; ++r)
        log_space::log_softmax_row_backward(lc.data() + r * lc.outerStride(), &glc(r, 0), &g(r, 0), k);
    }
  }
  if (has_termination) {
    const int tid = n.inputs[static_cast<std::size_t>(input)];
    if (tape.node(tid).requires_grad) {
      // d log sigmoid(x) / dx = sigmoid(-x) = 1 - beta; d log sigmoid(-x) / dx = -beta.
      MatrixT<T>& g = tape.grad_buffer(tid);
      g.array() += glb.array() * l1b.array().exp() - gl1b.array() * lb.array().exp();
    }
  }
}

#define HO2_INSTANTIATE_OPTION_LOGITS(T)                                                                              \
  template void check_option_logits<T>(const OptionLogits<T>&, int);                                                  \
  template void option_log_terms<T>(const OptionLogits<T>&, RowBlock<T>, RowBlock<T>, RowBlock<T>);                   \
  template std::vector<BasicVar<T>> option_logit_inputs<T>(const OptionLogits<T>&);                                   \
  template void option_log_terms_backward<T>(BasicTape<T>&, int, int, bool, bool, ConstRowBlock<T>, ConstRowBlock<T>, \
                                             ConstRowBlock<T>, const MatrixT<T>&, const MatrixT<T>&,                  \
                                             const MatrixT<T>&);
HO2_INSTANTIATE_OPTION_LOGITS(float)
HO2_INSTANTIATE_OPTION_LOGITS(double)
#undef HO2_INSTANTIATE_OPTION_LOGITS

}  // namespace ho2
