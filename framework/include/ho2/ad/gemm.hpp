#pragma once
// The tape's matrix product: C = op(A) op(B) (+ C), op = identity or transpose, on
// row-major blocks. Single precision runs the kernels chosen at run time from the CPU
// (HO2_KERNELS overrides): a packed register-tile kernel, 12 x 32 on AVX-512 or 6 x 16
// on AVX2 + FMA, with a kernel of its own for outputs narrower than 16 columns that
// vectorises along the depth or along the rows (docs/benchmarks.md has their rates
// against Eigen, OpenBLAS, BLIS and oneDNN). Double precision, CPUs without AVX2 and
// tiny products go through Eigen. Either way the result does not depend on the
// thread count: every entry of C is summed in the same order by one thread.
#include "ho2/ad/tape.hpp"

#include <type_traits>

namespace ho2::detail {

// A row-major block: data, rows, cols and the distance between rows.
template <class T>
struct MatrixView {
  T* data;
  Eigen::Index rows, cols, stride;
  operator MatrixView<const T>() const { return {data, rows, cols, stride}; }
};

template <class T>
MatrixView<const T> view(const MatrixT<T>& m) {
  return {m.data(), m.rows(), m.cols(), m.cols()};
}
template <class T>
MatrixView<T> view(MatrixT<T>& m) {
  return {m.data(), m.rows(), m.cols(), m.cols()};
}
enum class Op { kNone, kTranspose };

// The single-precision kernels this process runs: "avx512", "avx2" (the packed and
// narrow kernels of that instruction set) or "eigen" (Eigen 3.4's). The best the CPU
// has, or the one the environment variable HO2_KERNELS names; throws
// std::runtime_error when HO2_KERNELS names an unknown set or one the CPU lacks.
// `ho2 --version` prints it.
const char* gemm_kernels();

// What the product's store applies to every finished entry of c.
enum class Epilogue { kNone, kElu };  // kElu: v for v > 0, exp(v) - 1 otherwise

// A one-column output layer reduced from the finished entries of c as they are
// stored (the scalar head on a torso's last layer, fused with it): out[i] = bias[h] +
// sum_j c(i, j) * weights[h * weight_stride + j] with h = head[i] (head null: h = 0),
// summed like the narrow-output product of c by that column, so the result equals
// that product bit for bit where both run the AVX-512 or the AVX2 kernels. The packed
// kernel then does not write c's final entries (c must still be a buffer of c's
// shape: earlier depth blocks accumulate in it).
template <class T>
struct RowDot {
  const T* weights;
  Eigen::Index weight_stride;
  const T* bias;
  const int* head;
  T* out;
};

// c = op_a(a) * op_b(b), or c += op_a(a) * op_b(b) when `accumulate`, or with a bias
// (not accumulating) c = bias + op_a(a) * op_b(b) in the same pass, the bias a row of
// cols(c) values (bias_stride 0) or a rows(c) x cols(c) matrix whose rows are
// bias_stride apart; the epilogue is applied to the result as it is stored (a fused
// activation). c must already have the product's shape. Threads over rows of c
// (ho2::num_threads()) when the product is large and the caller is not inside a
// parallel region. T is taken from c; a and b may be views of mutable or const matrices.
// row_dot (optional) adds the fused output layer above.
template <class T>
void gemm(std::type_identity_t<MatrixView<const T>> a, Op op_a, std::type_identity_t<MatrixView<const T>> b, Op op_b,
          MatrixView<T> c, bool accumulate, const T* bias = nullptr, Epilogue epilogue = Epilogue::kNone,
          Eigen::Index bias_stride = 0, const RowDot<T>* row_dot = nullptr);

}  // namespace ho2::detail
