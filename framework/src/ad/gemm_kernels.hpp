#pragma once
// The single-precision kernel sets behind detail::gemm (ho2/ad/gemm.hpp), the elu
// (elu.hpp), the tanh (tanh.hpp) and the layer norm's rows (layer_norm_rows.hpp), one
// per instruction set. Every build compiles all of them, each file's
// kernels with its instruction set enabled for those functions alone (#pragma GCC
// target), so a portable build carries the AVX-512 and the AVX2 + FMA kernels and
// runs the best one the CPU has; gemm_dispatch.cpp chooses once per process.
// Internal to src/ad/.
#include "ho2/ad/gemm.hpp"
#include "layer_norm_rows.hpp"

#include <cstdint>
#include <vector>

namespace ho2::detail {

// Products below this many multiply-adds go to Eigen's kernels: packing costs more
// than it saves. Outputs narrower than kNarrowCols go to the narrow kernel, depths
// below kShallowDepth (and outputs at least kNarrowCols wide) to the shallow one.
inline constexpr double kMinPackedMacs = double(1 << 16);
inline constexpr Eigen::Index kNarrowCols = 16;
inline constexpr Eigen::Index kShallowDepth = 4;
// Below this many multiply-adds, one thread: a fork/join and the shared panel cost more.
inline constexpr double kMinParallelMacs = 64.0 * kMinPackedMacs;

// A cache-line aligned buffer of at least `floats` floats kept by the calling thread
// (the narrow and shallow products' copies of B), its contents unspecified.
inline float* thread_scratch(std::size_t floats) {
  thread_local std::vector<float> buffer;
  constexpr std::size_t kLine = 64 / sizeof(float);
  if (buffer.size() < floats + kLine) buffer.resize(floats + kLine);
  const auto address = reinterpret_cast<std::uintptr_t>(buffer.data());
  return buffer.data() + ((64 - address % 64) % 64) / sizeof(float);
}

// How a tile of C starts: overwritten, added to, or overwritten by bias + product.
enum class Start { kStore, kAdd, kBias };

// A strip's share of a RowDot: each row's weights and a one-vector partial sum per
// row, carried across the strip's panels (the tile's entries are reduced instead of
// stored). Sized for the largest tile (12 rows of 16 lanes).
struct StripDot {
  static constexpr int kMaxRows = 12, kMaxLanes = 16;
  const float* weights[kMaxRows];
  alignas(64) float partial[kMaxRows][kMaxLanes];
};

// One micro-kernel call: the tile of C at c (rows x cols of a height x kNr tile, rows
// ldc apart) = or += the product of a strip of A, kc deep (packed: entry (r, k) at
// ap[k * height + r]; lda != 0: A's own rows, entry (r, k) at ap[r * lda + k]) and a
// panel of B (row k at bp + k * ldb). With Start::kBias, bias points at the tile's
// first entry of the bias row (bias_stride 0) or of the bias matrix (bias_stride: its
// row distance). With dot, the finished rows are added to the strip's RowDot
// partial sums instead of being stored (col: the tile's first column of C).
struct TileCall {
  Start start;
  Epilogue epilogue;
  int height;
  const float* ap;
  Eigen::Index lda;
  int kc;
  const float* bp;
  Eigen::Index ldb;
  float* c;
  Eigen::Index ldc;
  int rows, cols;
  const float* bias;
  Eigen::Index bias_stride;
  StripDot* dot;
  Eigen::Index col;
};

// The register tile of an instruction set: kMr rows (kMrTail for what is left below
// the kMr-row strips) by kNr columns, two vectors of kLanes. run computes one tile;
// sum_lanes adds up a StripDot partial sum of kLanes in the order the set's narrow
// kernel adds its lanes, so a fused RowDot equals the narrow product bit for bit.
struct Avx512Tile {  // gemm_avx512.cpp
  static constexpr int kMr = 12, kMrTail = 8, kNr = 32, kLanes = 16;
  static void run(const TileCall& call);
  static float sum_lanes(const float* partial);
};
struct Avx2Tile {  // gemm_avx2.cpp: 12 accumulators, two B vectors and a broadcast in 16 ymm
  static constexpr int kMr = 6, kMrTail = 4, kNr = 16, kLanes = 8;
  static void run(const TileCall& call);
  static float sum_lanes(const float* partial);
};

// The packed product with Tile's register tile (gemm_packed.cpp): detail::gemm in
// single precision for a depth of at least 1.
template <class Tile>
void packed_gemm(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                 bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue,
                 const RowDot<float>* row_dot);

// One instruction set's kernels. The packed product is packed_gemm of its tile; the
// narrow one takes outputs of 1 .. kNarrowCols - 1 columns and a depth of at least 1,
// the shallow one depths of 1 .. kShallowDepth - 1, both over `threads` threads; elu
// writes y[i] = elu(x[i]) for n entries (x == y allowed), the same values as the
// products' fused epilogue, tanh likewise; layer_norm computes a block of rows. The
// Eigen set has none of them.
struct FloatKernels {
  const char* name;      // what `ho2 --version` and HO2_KERNELS call it
  const char* features;  // the CPU features it needs, named in the error when they are missing
  bool (*cpu_has)();
  void (*packed)(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                 bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue,
                 const RowDot<float>* row_dot);
  void (*narrow)(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                 bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue, int threads);
  void (*shallow)(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                  bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue, int threads);
  void (*elu)(const float* x, float* y, Eigen::Index n);
  void (*tanh)(const float* x, float* y, Eigen::Index n);
  void (*layer_norm)(const LayerNormBlock& block);
};

extern const FloatKernels kAvx512Kernels;  // gemm_avx512.cpp
extern const FloatKernels kAvx2Kernels;    // gemm_avx2.cpp

// The kernels this process runs (gemm_dispatch.cpp): HO2_KERNELS's choice, else the
// best the CPU has; chosen on the first call. Throws std::runtime_error when
// HO2_KERNELS names an unknown set or one the CPU cannot run.
const FloatKernels& float_kernels();

}  // namespace ho2::detail
