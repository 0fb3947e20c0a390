// The tape's matrix product (see ho2/ad/gemm.hpp): the shape checks, Eigen's kernels
// (double precision, tiny products, and single precision where the chosen kernel set
// is Eigen's) and the hand-off to the chosen single-precision kernels
// (gemm_kernels.hpp: packed_gemm with the set's register tile, its narrow and shallow
// products).
#include "ho2/ad/gemm.hpp"

#include "elu.hpp"
#include "gemm_kernels.hpp"
#include "ho2/ad/parallel.hpp"
#include "ho2/threads.hpp"

#include <omp.h>

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace ho2::detail {
namespace {

template <class T>
using Map = Eigen::Map<MatrixT<T>, 0, Eigen::OuterStride<>>;
template <class T>
using ConstMap = Eigen::Map<const MatrixT<T>, 0, Eigen::OuterStride<>>;

// Rows r0 .. r0 + rows - 1 of c through Eigen's (single-threaded) kernels.
template <class T>
void eigen_gemm_rows(MatrixView<const T> a, Op op_a, MatrixView<const T> b, Op op_b, MatrixView<T> c,
                     bool accumulate, const T* bias, Eigen::Index bias_stride, Epilogue epilogue, Eigen::Index r0,
                     Eigen::Index rows) {
  const bool ta = op_a == Op::kTranspose, tb = op_b == Op::kTranspose;
  const Eigen::Index depth = ta ? a.rows : a.cols;
  // op(A)'s rows r0.. are A's rows r0.. or, transposed, A's columns r0..
  const ConstMap<T> am(ta ? a.data + r0 : a.data + r0 * a.stride, ta ? depth : rows, ta ? rows : depth,
                       Eigen::OuterStride<>(a.stride));
  const ConstMap<T> bm(b.data, b.rows, b.cols, Eigen::OuterStride<>(b.stride));
  Map<T> cm(c.data + r0 * c.stride, rows, c.cols, Eigen::OuterStride<>(c.stride));
  if (!accumulate && bias != nullptr && bias_stride == 0)
    cm.rowwise() = Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>(bias, c.cols);
  else if (!accumulate && bias != nullptr)
    cm = ConstMap<T>(bias + r0 * bias_stride, rows, c.cols, Eigen::OuterStride<>(bias_stride));
  else if (!accumulate)
    cm.setZero();
  if (!ta && !tb) cm.noalias() += am * bm;
  else if (ta && !tb) cm.noalias() += am.transpose() * bm;
  else if (!ta && tb) cm.noalias() += am * bm.transpose();
  else cm.noalias() += am.transpose() * bm.transpose();
  if (epilogue == Epilogue::kElu)
    for (Eigen::Index r = 0; r < rows; ++r) elu(cm.row(r).data(), cm.row(r).data(), c.cols);
}

// Eigen's kernels sum an entry of C in an order that depends on where its row falls
// in the block they are given (some row groups keep extra accumulators), so C is cut
// into fixed blocks of kEigenRowBlock rows whatever the thread count, and threads
// take whole blocks: every entry is summed the same way by one or by two threads.
constexpr Eigen::Index kEigenRowBlock = 128;
constexpr double kEigenMinParallelMacs = double(1 << 22);

template <class T>
void eigen_gemm(MatrixView<const T> a, Op op_a, MatrixView<const T> b, Op op_b, MatrixView<T> c, bool accumulate,
                const T* bias, Eigen::Index bias_stride, Epilogue epilogue) {
  const Eigen::Index m = c.rows;
  const int blocks = static_cast<int>((m + kEigenRowBlock - 1) / kEigenRowBlock);
  const double macs = double(m) * double(c.cols) * double(op_a == Op::kNone ? a.cols : a.rows);
  const int threads = omp_in_parallel() || macs < kEigenMinParallelMacs ? 1 : std::min(ho2::num_threads(), blocks);
  parallel_items(blocks, threads, [&](int block, int) {
    const Eigen::Index r0 = block * kEigenRowBlock;
    eigen_gemm_rows(a, op_a, b, op_b, c, accumulate, bias, bias_stride, epilogue, r0,
                    std::min(kEigenRowBlock, m - r0));
  });
}

// The RowDot of a product computed without it: c is complete, so the sums are taken
// from it, one product (by the narrow kernel where it exists) per run of consecutive
// rows with the same head (one run without heads).
template <class T>
void row_dot_from(MatrixView<const T> c, const RowDot<T>& dot) {
  auto head_of = [&](Eigen::Index i) { return dot.head != nullptr ? dot.head[i] : 0; };
  for (Eigen::Index begin = 0, end = 0; begin < c.rows; begin = end) {
    const int h = head_of(begin);
    for (end = begin + 1; end < c.rows && head_of(end) == h;) ++end;
    const MatrixView<const T> rows{c.data + begin * c.stride, end - begin, c.cols, c.stride};
    const MatrixView<const T> w{dot.weights + h * dot.weight_stride, c.cols, 1, 1};
    MatrixView<T> out{dot.out + begin, end - begin, 1, 1};
    gemm<T>(rows, Op::kNone, w, Op::kNone, out, false, dot.bias + h);
  }
}

}  // namespace

template <class T>
void gemm(std::type_identity_t<MatrixView<const T>> a, Op op_a, std::type_identity_t<MatrixView<const T>> b, Op op_b,
          MatrixView<T> c, bool accumulate, const T* bias, Epilogue epilogue, Eigen::Index bias_stride,
          const RowDot<T>* row_dot) {
  const Eigen::Index m = op_a == Op::kNone ? a.rows : a.cols;
  const Eigen::Index depth = op_a == Op::kNone ? a.cols : a.rows;
  const Eigen::Index depth_b = op_b == Op::kNone ? b.rows : b.cols;
  const Eigen::Index n = op_b == Op::kNone ? b.cols : b.rows;
  if (depth != depth_b || c.rows != m || c.cols != n) throw std::invalid_argument("gemm: shapes do not match");
  if (m == 0 || n == 0) return;
  if constexpr (std::is_same_v<T, float>) {
    const FloatKernels& kernels = float_kernels();
    const double macs = double(m) * double(n) * double(depth);
    const bool narrow = n < kNarrowCols, shallow = !narrow && depth < kShallowDepth;
    if (kernels.narrow != nullptr && depth > 0 && (narrow || shallow)) {
      const int threads = omp_in_parallel() || macs < kMinParallelMacs ? 1 : ho2::num_threads();
      (narrow ? kernels.narrow : kernels.shallow)(a, op_a, b, op_b, c, accumulate, bias, bias_stride, epilogue,
                                                  threads);
      if (row_dot != nullptr) row_dot_from<T>(c, *row_dot);
      return;
    }
    if (kernels.packed != nullptr && depth > 0 && macs >= kMinPackedMacs) {
      kernels.packed(a, op_a, b, op_b, c, accumulate, bias, bias_stride, epilogue, row_dot);
      return;
    }
  }
  eigen_gemm(a, op_a, b, op_b, c, accumulate, bias, bias_stride, epilogue);
  if (row_dot != nullptr) row_dot_from<T>(c, *row_dot);
}

template void gemm<float>(MatrixView<const float>, Op, MatrixView<const float>, Op, MatrixView<float>, bool,
                          const float*, Epilogue, Eigen::Index, const RowDot<float>*);
template void gemm<double>(MatrixView<const double>, Op, MatrixView<const double>, Op, MatrixView<double>, bool,
                           const double*, Epilogue, Eigen::Index, const RowDot<double>*);

}  // namespace ho2::detail
