// The tape's matrix product (see ho2/ad/gemm.hpp). The single-precision kernel follows
// the Goto/BLIS layout: op(B) is read in 32-column panels (in place when it is an
// untransposed matrix of whole panels, otherwise packed once per depth block into a
// buffer shared by all threads), each 12-row strip of op(A) is read in place (a whole
// strip of an untransposed A) or packed into a thread's own buffer (kept in L1), and
// the micro-kernel holds a 12 x 32 tile of C in 24 zmm registers, so every k costs two
// vector loads and twelve broadcasts for 24 FMAs (8-row strips and tiles take what
// is left below the 12-row strips).
#include "ho2/ad/gemm.hpp"

#include "elu.hpp"
#include "gemm_narrow.hpp"
#include "ho2/ad/parallel.hpp"
#include "ho2/threads.hpp"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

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
  if (epilogue == Epilogue::kElu) cm = cm.unaryExpr(EluFunctor<T>{});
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

#if defined(__AVX512F__)
constexpr int kMr = 12;   // rows of the register tile
constexpr int kMrTail = 8;  // rows of the tile for what is left below the 12-row strips
constexpr int kNr = 32;   // columns of the register tile: two zmm vectors
constexpr int kKc = 256;  // depth block: a packed strip of A is kMr * kKc floats (12 KiB)

// Addresses this many floats apart (4 KiB) fall in the same L1 cache set.
constexpr Eigen::Index kSetPeriod = 4096 / sizeof(float);

// Below this many multiply-adds packing costs more than it saves and Eigen's kernels
// are used; outputs narrower than one vector go to narrow_gemm.
constexpr double kMinMacs = double(1 << 16);
// Below this many, one thread: a fork/join and the shared panel costs more.
constexpr double kMinParallelMacs = 64.0 * kMinMacs;

// One line of a packed strip or panel: count values, then zeros up to width.
template <int width>
[[gnu::always_inline]] inline void copy_padded(const float* src, int count, float* dst) {
  int i = 0;
  for (; i < count; ++i) dst[i] = src[i];
  for (; i < width; ++i) dst[i] = 0.0f;
}

// Lane `lane` of a packed strip or panel (dst[k * width + lane] for k in [k0, kc)):
// src[k], or zeros for a lane past the matrix (src null).
template <int width>
[[gnu::always_inline]] inline void scatter_lane(const float* src, int k0, int kc, float* dst, int lane) {
  if (src == nullptr) {
    for (int k = k0; k < kc; ++k) dst[k * width + lane] = 0.0f;
    return;
  }
  for (int k = k0; k < kc; ++k) dst[k * width + lane] = src[k];
}

// dst[k * width + r] = src[r * stride + k] for r < rows, k < kc (zeros for rows past
// `rows`): `rows` lines of a matrix, each contiguous in k, interleaved into a strip or
// panel. Whole groups of four lines go by 4 x 4 blocks transposed in registers, four
// times fewer memory operations than the element loop (7% of a product).
template <int width>
void interleave_lines(const float* src, Eigen::Index stride, int rows, int kc, float* dst) {
  const int grouped = rows / 4 * 4;
  int k0 = 0;
  if (grouped > 0) {
    for (; k0 + 4 <= kc; k0 += 4) {
      for (int g = 0; g < grouped; g += 4) {
        __m128 r0 = _mm_loadu_ps(src + (g + 0) * stride + k0);
        __m128 r1 = _mm_loadu_ps(src + (g + 1) * stride + k0);
        __m128 r2 = _mm_loadu_ps(src + (g + 2) * stride + k0);
        __m128 r3 = _mm_loadu_ps(src + (g + 3) * stride + k0);
        _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
        _mm_storeu_ps(dst + (k0 + 0) * width + g, r0);
        _mm_storeu_ps(dst + (k0 + 1) * width + g, r1);
        _mm_storeu_ps(dst + (k0 + 2) * width + g, r2);
        _mm_storeu_ps(dst + (k0 + 3) * width + g, r3);
      }
      for (int r = grouped; r < width; ++r)
        for (int k = k0; k < k0 + 4; ++k) dst[k * width + r] = r < rows ? src[r * stride + k] : 0.0f;
    }
  }
  for (int r = 0; r < width; ++r) scatter_lane<width>(r < rows ? src + r * stride : nullptr, k0, kc, dst, r);
}

// ap[k * mr + r] = op(A)(row + r, depth + k), rows past `rows` zero.
template <int mr>
void pack_a(MatrixView<const float> a, Op op, Eigen::Index row, int rows, Eigen::Index depth, int kc, float* ap) {
  if (op == Op::kTranspose) {
    for (int k = 0; k < kc; ++k) copy_padded<mr>(a.data + (depth + k) * a.stride + row, rows, ap + k * mr);
    return;
  }
  interleave_lines<mr>(a.data + row * a.stride + depth, a.stride, rows, kc, ap);
}

// How a product's m rows are cut into strips: `twelves` strips of kMr rows, then
// `tail` strips of `tail_height` rows, the last one partial where m asks. A remainder
// of 1-8 rows goes to kMrTail-row strips (1-4 rows: the last 12-row strip and the
// remainder as two), whose kernel costs two thirds of the 12-row one: as a partial
// 12-row strip, the 4 rows left of a 256-row product would cost a full strip (5% of it).
// A remainder of 9-11 rows stays one partial 12-row strip.
struct StripPlan {
  int twelves = 0, tail = 0, tail_height = kMrTail;
  explicit StripPlan(Eigen::Index m) {
    twelves = int(m / kMr);
    const int rest = int(m % kMr);
    if (rest > kMrTail) {
      tail = 1;
      tail_height = kMr;
    } else if (rest > kMr - kMrTail || (rest > 0 && twelves == 0)) {
      tail = 1;
    } else if (rest > 0) {
      --twelves;
      tail = 2;
    }
  }
  int count() const { return twelves + tail; }
  Eigen::Index row(int s) const {
    return s < twelves ? Eigen::Index(s) * kMr : Eigen::Index(twelves) * kMr + Eigen::Index(s - twelves) * tail_height;
  }
  int height(int s) const { return s < twelves ? kMr : tail_height; }
};

// bp[k * kNr + j] = op(B)(depth + k, col + j), columns past `cols` zero.
void pack_b(MatrixView<const float> b, Op op, Eigen::Index col, int cols, Eigen::Index depth, int kc, float* bp) {
  if (op == Op::kNone) {
    for (int k = 0; k < kc; ++k) copy_padded<kNr>(b.data + (depth + k) * b.stride + col, cols, bp + k * kNr);
    return;
  }
  // op(B)(k, j) = B(j, k): column j of the panel is row col + j of B
  interleave_lines<kNr>(b.data + col * b.stride + depth, b.stride, cols, kc, bp);
}

// How a tile of C starts: overwritten, added to, or overwritten by bias + product.
enum class Start { kStore, kAdd, kBias };

template <Epilogue epilogue>
inline __m512 finish(__m512 v) {
  if constexpr (epilogue == Epilogue::kElu) return elu_ps(v);
  return v;
}

// A strip's share of a RowDot: each row's weights and a 16-lane partial sum per row,
// carried across the strip's panels (the tile's entries are reduced instead of stored).
struct StripDot {
  const float* weights[kMr];
  alignas(64) float partial[kMr][16];
};

// Row r of a finished tile: v0, v1 (columns col .. col + 31, lanes past m0 / m1 off)
// stored at p, or with a RowDot added to the row's partial sum instead, columns
// col + l then col + 16 + l (the narrow product's order).
template <bool masked>
inline void emit_row(float* p, __m512 v0, __m512 v1, __mmask16 m0, __mmask16 m1, StripDot* dot, int r,
                     Eigen::Index col) {
  if (dot != nullptr) {
    const float* w = dot->weights[r] + col;
    const __m512 w0 = masked ? _mm512_maskz_loadu_ps(m0, w) : _mm512_loadu_ps(w);
    const __m512 w1 = masked ? _mm512_maskz_loadu_ps(m1, w + 16) : _mm512_loadu_ps(w + 16);
    _mm512_store_ps(dot->partial[r], _mm512_fmadd_ps(v1, w1, _mm512_fmadd_ps(v0, w0, _mm512_load_ps(dot->partial[r]))));
    return;
  }
  if constexpr (masked) {
    _mm512_mask_storeu_ps(p, m0, v0);
    _mm512_mask_storeu_ps(p + 16, m1, v1);
  } else {
    _mm512_storeu_ps(p, v0);
    _mm512_storeu_ps(p + 16, v1);
  }
}

// C tile (rows x cols of an mr x kNr tile at c) = or += the product of a strip of A
// (packed: entry (r, k) at ap[k * mr + r]; direct_a: A's own rows, at ap[r * lda + k])
// and a panel of B (row k at bp + k * ldb: kNr when packed);
// with Start::kBias, bias points at the tile's first entry of the bias row (stride 0)
// or of the bias matrix (stride: its row distance).
template <Start start, Epilogue epilogue, bool direct_a, int mr>
inline void micro_kernel(int kc, const float* __restrict ap, Eigen::Index lda, const float* __restrict bp,
                         Eigen::Index ldb, float* c, Eigen::Index ldc, int rows, int cols, const float* bias,
                         Eigen::Index bias_stride, StripDot* dot, Eigen::Index col) {
  __m512 acc[mr][2];
#pragma GCC unroll 12
  for (int r = 0; r < mr; ++r) acc[r][0] = acc[r][1] = _mm512_setzero_ps();
#pragma GCC unroll 4
  for (int k = 0; k < kc; ++k) {
    const __m512 b0 = _mm512_loadu_ps(bp + k * ldb);
    const __m512 b1 = _mm512_loadu_ps(bp + k * ldb + 16);
#pragma GCC unroll 12
    for (int r = 0; r < mr; ++r) {
      const __m512 a = _mm512_set1_ps(direct_a ? ap[r * lda + k] : ap[k * mr + r]);
      acc[r][0] = _mm512_fmadd_ps(a, b0, acc[r][0]);
      acc[r][1] = _mm512_fmadd_ps(a, b1, acc[r][1]);
    }
  }
  const __mmask16 m0 = cols >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << cols) - 1);
  const __mmask16 m1 = cols >= 32 ? __mmask16(0xFFFF) : cols <= 16 ? __mmask16(0) : __mmask16((1u << (cols - 16)) - 1);
  __m512 base0 = _mm512_setzero_ps(), base1 = _mm512_setzero_ps();
  if constexpr (start == Start::kBias) {
    base0 = _mm512_maskz_loadu_ps(m0, bias);
    base1 = _mm512_maskz_loadu_ps(m1, bias + 16);
  }
  // A whole tile is stored without masks: masked stores cost 2-3% of a product
  // even with every lane set.
  if (rows == mr && cols == kNr) {
#pragma GCC unroll 12
    for (int r = 0; r < mr; ++r) {
      float* p = c + r * ldc;
      if constexpr (start == Start::kAdd) {
        base0 = _mm512_loadu_ps(p);
        base1 = _mm512_loadu_ps(p + 16);
      } else if constexpr (start == Start::kBias) {
        if (bias_stride != 0) {
          base0 = _mm512_loadu_ps(bias + r * bias_stride);
          base1 = _mm512_loadu_ps(bias + r * bias_stride + 16);
        }
      }
      emit_row<false>(p, finish<epilogue>(_mm512_add_ps(base0, acc[r][0])),
                      finish<epilogue>(_mm512_add_ps(base1, acc[r][1])), m0, m1, dot, r, col);
    }
    return;
  }
#pragma GCC unroll 12
  for (int r = 0; r < mr; ++r) {
    if (r >= rows) break;
    float* p = c + r * ldc;
    if constexpr (start == Start::kAdd) {
      base0 = _mm512_maskz_loadu_ps(m0, p);
      base1 = _mm512_maskz_loadu_ps(m1, p + 16);
    } else if constexpr (start == Start::kBias) {
      if (bias_stride != 0) {
        base0 = _mm512_maskz_loadu_ps(m0, bias + r * bias_stride);
        base1 = _mm512_maskz_loadu_ps(m1, bias + r * bias_stride + 16);
      }
    }
    emit_row<true>(p, finish<epilogue>(_mm512_add_ps(base0, acc[r][0])), finish<epilogue>(_mm512_add_ps(base1, acc[r][1])),
                   m0, m1, dot, r, col);
  }
}

// The packed panels of op(B), grown once per calling thread and reused.
std::vector<float>& panel_buffer() {
  thread_local std::vector<float> buffer;
  return buffer;
}

// [begin, end) of `count` items for part `part` of `parts` (static split).
inline std::pair<int, int> share(int count, int part, int parts) {
  const int chunk = (count + parts - 1) / parts;
  return {std::min(count, part * chunk), std::min(count, (part + 1) * chunk)};
}

// One micro-kernel call with the start, the epilogue, the strip's layout and its
// height as compile-time choices (lda: the row distance of a direct strip).
inline void run_tile(Start start, Epilogue epilogue, int height, const float* ap, Eigen::Index lda, int kc,
                     const float* bp, Eigen::Index ldb, float* c, Eigen::Index ldc, int rows, int cols,
                     const float* bias, Eigen::Index bias_stride, StripDot* dot, Eigen::Index col) {
  auto call = [&]<Start s, Epilogue e, bool direct, int mr>() {
    micro_kernel<s, e, direct, mr>(kc, ap, lda, bp, ldb, c, ldc, rows, cols, bias, bias_stride, dot, col);
  };
  auto with_start = [&]<Epilogue e, bool direct, int mr>() {
    switch (start) {
      case Start::kStore: return call.template operator()<Start::kStore, e, direct, mr>();
      case Start::kAdd: return call.template operator()<Start::kAdd, e, direct, mr>();
      case Start::kBias: return call.template operator()<Start::kBias, e, direct, mr>();
    }
  };
  auto with_epilogue = [&]<bool direct, int mr>() {
    if (epilogue == Epilogue::kElu) return with_start.template operator()<Epilogue::kElu, direct, mr>();
    return with_start.template operator()<Epilogue::kNone, direct, mr>();
  };
  auto with_layout = [&]<int mr>() {
    if (lda != 0) return with_epilogue.template operator()<true, mr>();
    return with_epilogue.template operator()<false, mr>();
  };
  if (height == kMrTail) return with_layout.template operator()<kMrTail>();
  with_layout.template operator()<kMr>();
}

void packed_gemm(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                 bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue,
                 const RowDot<float>* row_dot) {
  const Eigen::Index m = c.rows, n = c.cols;
  const Eigen::Index depth_total = op_a == Op::kNone ? a.cols : a.rows;
  const int panels = int((n + kNr - 1) / kNr);
  const StripPlan plan(m);
  const int strips = plan.count();
  // An untransposed B whose columns fill whole panels is read in place, row k of a
  // panel at b + k * stride: the kernel streams it from cache all the same, and
  // packing it would cost 2.5% of a learner step, stores into a buffer that the
  // step's activations push out of L2 in between.
  const bool direct_b = op_b == Op::kNone && n % kNr == 0;
  // Packed panels start on a cache line: the kernel's two vector loads per step must
  // not straddle lines (std::vector guarantees only 16-byte alignment).
  float* bp = nullptr;
  if (!direct_b) {
    std::vector<float>& buffer = panel_buffer();
    constexpr std::size_t kLine = 64 / sizeof(float);
    const std::size_t need = std::size_t(panels) * kKc * kNr + kLine;
    if (buffer.size() < need) buffer.resize(need);
    const auto address = reinterpret_cast<std::uintptr_t>(buffer.data());
    bp = buffer.data() + ((64 - address % 64) % 64) / sizeof(float);
  }
  const double macs = double(m) * double(n) * double(depth_total);
  const int threads = omp_in_parallel() || macs < kMinParallelMacs ? 1 : std::min(ho2::num_threads(), strips);
  for (Eigen::Index depth = 0; depth < depth_total; depth += kKc) {
    const int kc = int(std::min<Eigen::Index>(kKc, depth_total - depth));
    const Start start = accumulate || depth > 0 ? Start::kAdd : bias != nullptr ? Start::kBias : Start::kStore;
    const Epilogue last = depth + kc == depth_total ? epilogue : Epilogue::kNone;  // only on finished entries
    auto pack_panels = [&](int part, int parts) {
      if (direct_b) return;
      const auto [begin, end] = share(panels, part, parts);
      for (int p = begin; p < end; ++p) {
        const Eigen::Index col = Eigen::Index(p) * kNr;
        pack_b(b, op_b, col, int(std::min<Eigen::Index>(kNr, n - col)), depth, kc, bp + std::size_t(p) * kKc * kNr);
      }
    };
    auto multiply_strips = [&](int part, int parts) {
      alignas(64) float ap[kMr * kKc];
      StripDot strip_dot;
      const auto [begin, end] = share(strips, part, parts);
      for (int s = begin; s < end; ++s) {
        const Eigen::Index row = plan.row(s);
        const int height = plan.height(s);
        const int rows = int(std::min<Eigen::Index>(height, m - row));
        // A whole strip of an untransposed A is read in place, its twelve rows
        // streamed by the kernel's broadcasts (3% faster than packing it, which costs
        // 9 us of a 512 x 256 x 256 product), unless its rows are a multiple of
        // 4 KiB apart: then all twelve fall in the same L1 sets and evict each other.
        const bool direct_a = op_a == Op::kNone && rows == height && a.stride % kSetPeriod != 0;
        const float* strip = direct_a ? a.data + row * a.stride + depth : ap;
        if (!direct_a && height == kMr) pack_a<kMr>(a, op_a, row, rows, depth, kc, ap);
        if (!direct_a && height == kMrTail) pack_a<kMrTail>(a, op_a, row, rows, depth, kc, ap);
        StripDot* dot = nullptr;
        if (row_dot != nullptr && depth + kc == depth_total) {  // the dot reads finished entries only
          dot = &strip_dot;
          for (int r = 0; r < kMr; ++r) {
            const int h = r < rows && row_dot->head != nullptr ? row_dot->head[row + r] : 0;
            dot->weights[r] = row_dot->weights + h * row_dot->weight_stride;
            for (float& v : dot->partial[r]) v = 0.0f;
          }
        }
        for (int p = 0; p < panels; ++p) {
          const Eigen::Index col = Eigen::Index(p) * kNr;
          const float* panel = direct_b ? b.data + depth * b.stride + col : bp + std::size_t(p) * kKc * kNr;
          const int cols = int(std::min<Eigen::Index>(kNr, n - col));
          run_tile(start, last, height, strip, direct_a ? a.stride : 0, kc, panel, direct_b ? b.stride : kNr,
                   c.data + row * c.stride + col, c.stride, rows, cols,
                   bias != nullptr ? bias + row * bias_stride + col : nullptr, bias_stride, dot, col);
        }
        if (dot == nullptr) continue;
        for (int r = 0; r < rows; ++r) {
          const int h = row_dot->head != nullptr ? row_dot->head[row + r] : 0;
          row_dot->out[row + r] = row_dot->bias[h] + _mm512_reduce_add_ps(_mm512_load_ps(dot->partial[r]));
        }
      }
    };
    if (threads == 1) {
      pack_panels(0, 1);
      multiply_strips(0, 1);
      continue;
    }
#pragma omp parallel num_threads(threads)
    {
      const int part = omp_get_thread_num(), parts = omp_get_num_threads();
      pack_panels(part, parts);
#pragma omp barrier
      multiply_strips(part, parts);
    }
  }
}
#endif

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

const char* gemm_kernels() {
#if defined(__AVX512F__)
  return "avx512";
#else
  return "eigen";
#endif
}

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
#if defined(__AVX512F__)
  if constexpr (std::is_same_v<T, float>) {
    const double macs = double(m) * double(n) * double(depth);
    if (depth > 0 && n < 16) {
      const int threads = omp_in_parallel() || macs < kMinParallelMacs ? 1 : ho2::num_threads();
      narrow_gemm(a, op_a, b, op_b, c, accumulate, bias, bias_stride, epilogue, threads);
      if (row_dot != nullptr) row_dot_from<T>(c, *row_dot);
      return;
    }
    if (depth > 0 && macs >= kMinMacs) {
      packed_gemm(a, op_a, b, op_b, c, accumulate, bias, bias_stride, epilogue, row_dot);
      return;
    }
  }
#endif
  eigen_gemm(a, op_a, b, op_b, c, accumulate, bias, bias_stride, epilogue);
  if (row_dot != nullptr) row_dot_from<T>(c, *row_dot);
}

template void gemm<float>(MatrixView<const float>, Op, MatrixView<const float>, Op, MatrixView<float>, bool,
                          const float*, Epilogue, Eigen::Index, const RowDot<float>*);
template void gemm<double>(MatrixView<const double>, Op, MatrixView<const double>, Op, MatrixView<double>, bool,
                           const double*, Epilogue, Eigen::Index, const RowDot<double>*);

}  // namespace ho2::detail
