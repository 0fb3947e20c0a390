// The packed single-precision product (gemm_kernels.hpp), the same for every register
// tile. It follows the Goto/BLIS layout: op(B) is read in kNr-column panels (in place
// when it is an untransposed matrix of whole panels, otherwise packed once per depth
// block into a buffer shared by all threads), each kMr-row strip of op(A) is read in
// place (a whole strip of an untransposed A) or packed into a thread's own buffer
// (kept in L1), and the instruction set's micro-kernel (Tile::run) holds a kMr x kNr
// tile of C in vector registers, so every k costs two vector loads and kMr broadcasts
// for 2 kMr FMAs (kMrTail-row strips and tiles take what is left below the kMr-row
// strips). Packing and threading are plain x86-64 (SSE) code; only the tile runs the
// instruction set's own.
#include "gemm_kernels.hpp"
#include "ho2/threads.hpp"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace ho2::detail {
namespace {

constexpr int kKc = 256;  // depth block: a packed 12-row strip of A is 12 KiB

// Addresses this many floats apart (4 KiB) fall in the same L1 cache set.
constexpr Eigen::Index kSetPeriod = 4096 / sizeof(float);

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

// bp[k * nr + j] = op(B)(depth + k, col + j), columns past `cols` zero.
template <int nr>
void pack_b(MatrixView<const float> b, Op op, Eigen::Index col, int cols, Eigen::Index depth, int kc, float* bp) {
  if (op == Op::kNone) {
    for (int k = 0; k < kc; ++k) copy_padded<nr>(b.data + (depth + k) * b.stride + col, cols, bp + k * nr);
    return;
  }
  // op(B)(k, j) = B(j, k): column j of the panel is row col + j of B
  interleave_lines<nr>(b.data + col * b.stride + depth, b.stride, cols, kc, bp);
}

// How a product's m rows are cut into strips: `full` strips of kMr rows, then `tail`
// strips of `tail_height` rows, the last one partial where m asks. A remainder of
// 1 .. kMrTail rows goes to kMrTail-row strips (up to kMr - kMrTail rows: the last
// full strip and the remainder as two), whose kernel costs about kMrTail / kMr of the
// full one: as a partial strip, the 4 rows left of a 256-row product would cost a
// whole 12-row strip (5% of it). A larger remainder stays one partial kMr-row strip.
template <class Tile>
struct StripPlan {
  int full = 0, tail = 0, tail_height = Tile::kMrTail;
  explicit StripPlan(Eigen::Index m) {
    full = int(m / Tile::kMr);
    const int rest = int(m % Tile::kMr);
    if (rest > Tile::kMrTail) {
      tail = 1;
      tail_height = Tile::kMr;
    } else if (rest > Tile::kMr - Tile::kMrTail || (rest > 0 && full == 0)) {
      tail = 1;
    } else if (rest > 0) {
      --full;
      tail = 2;
    }
  }
  int count() const { return full + tail; }
  Eigen::Index row(int s) const {
    return s < full ? Eigen::Index(s) * Tile::kMr
                    : Eigen::Index(full) * Tile::kMr + Eigen::Index(s - full) * tail_height;
  }
  int height(int s) const { return s < full ? Tile::kMr : tail_height; }
};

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

// The strip's StripDot for the last depth block: row r's head weights, sums zeroed.
void start_strip_dot(const RowDot<float>& row_dot, Eigen::Index row, int rows, StripDot& dot) {
  for (int r = 0; r < StripDot::kMaxRows; ++r) {
    const int h = r < rows && row_dot.head != nullptr ? row_dot.head[row + r] : 0;
    dot.weights[r] = row_dot.weights + h * row_dot.weight_stride;
    for (float& v : dot.partial[r]) v = 0.0f;
  }
}

}  // namespace

template <class Tile>
void packed_gemm(MatrixView<const float> a, Op op_a, MatrixView<const float> b, Op op_b, MatrixView<float> c,
                 bool accumulate, const float* bias, Eigen::Index bias_stride, Epilogue epilogue,
                 const RowDot<float>* row_dot) {
  static_assert(Tile::kNr == 2 * Tile::kLanes && Tile::kMr <= StripDot::kMaxRows &&
                Tile::kLanes <= StripDot::kMaxLanes);
  constexpr int kMr = Tile::kMr, kMrTail = Tile::kMrTail, kNr = Tile::kNr;
  const Eigen::Index m = c.rows, n = c.cols;
  const Eigen::Index depth_total = op_a == Op::kNone ? a.cols : a.rows;
  const int panels = int((n + kNr - 1) / kNr);
  const StripPlan<Tile> plan(m);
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
        pack_b<kNr>(b, op_b, col, int(std::min<Eigen::Index>(kNr, n - col)), depth, kc,
                    bp + std::size_t(p) * kKc * kNr);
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
        // A whole strip of an untransposed A is read in place, its rows streamed by
        // the kernel's broadcasts (3% faster than packing it, which costs 9 us of a
        // 512 x 256 x 256 product), unless its rows are a multiple of 4 KiB apart:
        // then all of them fall in the same L1 sets and evict each other.
        const bool direct_a = op_a == Op::kNone && rows == height && a.stride % kSetPeriod != 0;
        const float* strip = direct_a ? a.data + row * a.stride + depth : ap;
        if (!direct_a && height == kMr) pack_a<kMr>(a, op_a, row, rows, depth, kc, ap);
        if (!direct_a && height == kMrTail) pack_a<kMrTail>(a, op_a, row, rows, depth, kc, ap);
        const bool dot = row_dot != nullptr && depth + kc == depth_total;  // the dot reads finished entries only
        if (dot) start_strip_dot(*row_dot, row, rows, strip_dot);
        for (int p = 0; p < panels; ++p) {
          const Eigen::Index col = Eigen::Index(p) * kNr;
          const float* panel = direct_b ? b.data + depth * b.stride + col : bp + std::size_t(p) * kKc * kNr;
          Tile::run({start, last, height, strip, direct_a ? a.stride : 0, kc, panel, direct_b ? b.stride : kNr,
                     c.data + row * c.stride + col, c.stride, rows, int(std::min<Eigen::Index>(kNr, n - col)),
                     bias != nullptr ? bias + row * bias_stride + col : nullptr, bias_stride,
                     dot ? &strip_dot : nullptr, col});
        }
        if (!dot) continue;
        for (int r = 0; r < rows; ++r) {
          const int h = row_dot->head != nullptr ? row_dot->head[row + r] : 0;
          row_dot->out[row + r] = row_dot->bias[h] + Tile::sum_lanes(strip_dot.partial[r]);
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

template void packed_gemm<Avx512Tile>(MatrixView<const float>, Op, MatrixView<const float>, Op, MatrixView<float>,
                                      bool, const float*, Eigen::Index, Epilogue, const RowDot<float>*);
template void packed_gemm<Avx2Tile>(MatrixView<const float>, Op, MatrixView<const float>, Op, MatrixView<float>,
                                    bool, const float*, Eigen::Index, Epilogue, const RowDot<float>*);

}  // namespace ho2::detail
