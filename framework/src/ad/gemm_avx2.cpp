// The AVX2 + FMA kernel set (gemm_kernels.hpp): a 6 x 16 register tile (12 ymm
// accumulators, two B vectors and a broadcast: 15 of the 16 registers), the narrow
// product and the elu on 8-lane vectors. Compiled for AVX2 + FMA by #pragma GCC
// target whatever the build's flags; gemm_dispatch.cpp runs it only on a CPU that has
// both. Its elu gives the AVX-512 set's bits (the same operations, a 16-entry table
// read by two 8-entry permutes).
#include "gemm_kernels.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace ho2::detail {
namespace {

// Eight all-ones lanes then eight zero lanes: the mask of the first `count` lanes is
// the eight entries from 8 - count.
alignas(64) constexpr std::int32_t kMaskWindow[16] = {-1, -1, -1, -1, -1, -1, -1, -1, 0, 0, 0, 0, 0, 0, 0, 0};

// The vector operations the shared kernels (gemm_tile.hpp, gemm_narrow.hpp,
// elu_vector.hpp) are written in.
struct Avx2 {
  using Reg = __m256;
  using Mask = __m256i;
  static constexpr int kLanes = 8, kRegisters = 16;
  // The narrow kernel's row group: group * n accumulators within 10 of the 16 registers.
  static constexpr int kNarrowAccumulators = 10, kNarrowMaxGroup = 5;
  // The shallow kernel's rows per call: 2 x 4 accumulators and 2 broadcasts.
  static constexpr int kShallowRows = 2;

  static Reg zero() { return _mm256_setzero_ps(); }
  static Reg set1(float v) { return _mm256_set1_ps(v); }
  static Reg load(const float* p) { return _mm256_load_ps(p); }
  static Reg loadu(const float* p) { return _mm256_loadu_ps(p); }
  static void store(float* p, Reg v) { _mm256_store_ps(p, v); }
  static void storeu(float* p, Reg v) { _mm256_storeu_ps(p, v); }
  // The first `count` lanes (0 .. 8).
  static Mask first(int count) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kMaskWindow + kLanes - count));
  }
  static Reg load_masked(const float* p, Mask m) { return _mm256_maskload_ps(p, m); }
  static void store_masked(float* p, Reg v, Mask m) { _mm256_maskstore_ps(p, m, v); }
  static Reg add(Reg a, Reg b) { return _mm256_add_ps(a, b); }
  static Reg sub(Reg a, Reg b) { return _mm256_sub_ps(a, b); }
  static Reg mul(Reg a, Reg b) { return _mm256_mul_ps(a, b); }
  static Reg fmadd(Reg a, Reg b, Reg c) { return _mm256_fmadd_ps(a, b, c); }
  static Reg fnmadd(Reg a, Reg b, Reg c) { return _mm256_fnmadd_ps(a, b, c); }
  static Reg div(Reg a, Reg b) { return _mm256_div_ps(a, b); }
  // a where a > b (a < b), else b: b when either is NaN.
  static Reg max(Reg a, Reg b) { return _mm256_max_ps(a, b); }
  static Reg min(Reg a, Reg b) { return _mm256_min_ps(a, b); }
  // v with the lanes outside m set to zero.
  static Reg keep(Reg v, Mask m) { return _mm256_and_ps(v, _mm256_castsi256_ps(m)); }
  // ((l0 + l4) + (l2 + l6)) + ((l1 + l5) + (l3 + l7)).
  static float sum_lanes(Reg v) {
    __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    s = _mm_add_ps(s, _mm_movehl_ps(s, s));
    return _mm_cvtss_f32(_mm_add_ss(s, _mm_movehdup_ps(s)));
  }
  static float first_lane(Reg v) { return _mm256_cvtss_f32(v); }
  // table[index's low four mantissa bits]: both halves of the table permuted by the
  // low three bits, the fourth (moved to the sign bit) choosing between them.
  static Reg lookup16(const float* table, Reg index) {
    const __m256i bits = _mm256_castps_si256(index);
    const Reg low = _mm256_permutevar8x32_ps(_mm256_load_ps(table), bits);
    const Reg high = _mm256_permutevar8x32_ps(_mm256_load_ps(table + 8), bits);
    return _mm256_blendv_ps(low, high, _mm256_castsi256_ps(_mm256_slli_epi32(bits, 28)));
  }
  // v * 2^m for m in bits 4 .. 11 of s's mantissa (exp_nonpositive's shifted sum).
  static Reg add_to_exponent(Reg v, Reg s) {
    const __m256i two_to_m = _mm256_and_si256(_mm256_slli_epi32(_mm256_castps_si256(s), 19),
                                              _mm256_set1_epi32(static_cast<int>(0xFF800000u)));
    return _mm256_castsi256_ps(_mm256_add_epi32(_mm256_castps_si256(v), two_to_m));
  }
  // max(min(v, 0), -86): -min(|v|, 86) for v <= 0, the only lanes whose value is used.
  static Reg elu_argument(Reg v) { return _mm256_max_ps(_mm256_min_ps(v, zero()), set1(-86.0f)); }
  // e - 1 where v <= 0, v elsewhere (NaN included).
  static Reg elu_select(Reg v, Reg e) {
    return _mm256_blendv_ps(v, _mm256_sub_ps(e, set1(1.0f)), _mm256_cmp_ps(v, zero(), _CMP_LE_OQ));
  }
};

}  // namespace
}  // namespace ho2::detail

#include "gemm_narrow.hpp"
#include "layer_norm_vector.hpp"
#include "gemm_shallow.hpp"
#include "gemm_tile.hpp"

namespace ho2::detail {

static_assert(Avx2Tile::kLanes == Avx2::kLanes);

void Avx2Tile::run(const TileCall& call) { run_tile<Avx2, kMr, kMrTail>(call); }
float Avx2Tile::sum_lanes(const float* partial) { return Avx2::sum_lanes(Avx2::load(partial)); }

}  // namespace ho2::detail

#pragma GCC pop_options

namespace ho2::detail {
namespace {
bool cpu_has_avx2() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }
}  // namespace

const FloatKernels kAvx2Kernels{"avx2",
                                "AVX2 and FMA",
                                &cpu_has_avx2,
                                &packed_gemm<Avx2Tile>,
                                &narrow_gemm<Avx2>,
                                &shallow_gemm<Avx2>,
                                &elu_entries<Avx2>,
                                &tanh_entries<Avx2>,
                                &layer_norm_block<Avx2>};

}  // namespace ho2::detail
