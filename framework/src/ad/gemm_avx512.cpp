// The AVX-512 kernel set (gemm_kernels.hpp): a 12 x 32 register tile (24 zmm
// accumulators), the narrow product and the elu on 16-lane vectors. Compiled for
// AVX-512 F + DQ by #pragma GCC target whatever the build's flags, so a portable
// build carries it; gemm_dispatch.cpp runs it only on a CPU that has both.
#include "gemm_kernels.hpp"

#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq,avx2,fma")

namespace ho2::detail {
namespace {

// The vector operations the shared kernels (gemm_tile.hpp, gemm_narrow.hpp,
// elu_vector.hpp) are written in.
struct Avx512 {
  using Reg = __m512;
  using Mask = __mmask16;
  static constexpr int kLanes = 16, kRegisters = 32;
  // The narrow kernel's row group: group * n accumulators within 22 of the 32 registers.
  static constexpr int kNarrowAccumulators = 22, kNarrowMaxGroup = 8;
  // The shallow kernel's rows per call: 4 x 4 accumulators and 4 broadcasts.
  static constexpr int kShallowRows = 4;

  static Reg zero() { return _mm512_setzero_ps(); }
  static Reg set1(float v) { return _mm512_set1_ps(v); }
  static Reg load(const float* p) { return _mm512_load_ps(p); }
  static Reg loadu(const float* p) { return _mm512_loadu_ps(p); }
  static void store(float* p, Reg v) { _mm512_store_ps(p, v); }
  static void storeu(float* p, Reg v) { _mm512_storeu_ps(p, v); }
  // The first `count` lanes (0 .. 16).
  static Mask first(int count) { return Mask((1u << count) - 1); }
  static Reg load_masked(const float* p, Mask m) { return _mm512_maskz_loadu_ps(m, p); }
  static void store_masked(float* p, Reg v, Mask m) { _mm512_mask_storeu_ps(p, m, v); }
  static Reg add(Reg a, Reg b) { return _mm512_add_ps(a, b); }
  static Reg sub(Reg a, Reg b) { return _mm512_sub_ps(a, b); }
  static Reg mul(Reg a, Reg b) { return _mm512_mul_ps(a, b); }
  static Reg fmadd(Reg a, Reg b, Reg c) { return _mm512_fmadd_ps(a, b, c); }
  static Reg fnmadd(Reg a, Reg b, Reg c) { return _mm512_fnmadd_ps(a, b, c); }
  static Reg div(Reg a, Reg b) { return _mm512_div_ps(a, b); }
  // a where a > b (a < b), else b: b when either is NaN.
  static Reg max(Reg a, Reg b) { return _mm512_max_ps(a, b); }
  static Reg min(Reg a, Reg b) { return _mm512_min_ps(a, b); }
  // v with the lanes outside m set to zero.
  static Reg keep(Reg v, Mask m) { return _mm512_maskz_mov_ps(m, v); }
  // In _mm512_reduce_add_ps's order (halves, then quarters, then pairs), its 256-bit
  // halves taken by shuffles: its own extract trips GCC 12's -Wuninitialized under a
  // target pragma.
  static float sum_lanes(Reg v) {
    const __m256 high = __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15);
    const __m256 low = __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7);
    const __m256 halves = _mm256_add_ps(high, low);
    __m128 s = _mm_add_ps(_mm256_extractf128_ps(halves, 1), _mm256_castps256_ps128(halves));
    s = _mm_add_ps(s, _mm_movehl_ps(s, s));
    return _mm_cvtss_f32(_mm_add_ss(s, _mm_movehdup_ps(s)));
  }
  static float first_lane(Reg v) { return _mm512_cvtss_f32(v); }
  // table[index's low four mantissa bits], one register permute.
  static Reg lookup16(const float* table, Reg index) {
    return _mm512_permutexvar_ps(_mm512_castps_si512(index), _mm512_load_ps(table));
  }
  // v * 2^m for m in bits 4 .. 11 of s's mantissa (exp_nonpositive's shifted sum).
  static Reg add_to_exponent(Reg v, Reg s) {
    const __m512i two_to_m = _mm512_and_si512(_mm512_slli_epi32(_mm512_castps_si512(s), 19),
                                              _mm512_set1_epi32(static_cast<int>(0xFF800000u)));
    return _mm512_castsi512_ps(_mm512_add_epi32(_mm512_castps_si512(v), two_to_m));
  }
  // -min(|v|, 86): one AVX-512 DQ range instruction (min |.|, sign set).
  static Reg elu_argument(Reg v) { return _mm512_range_ps(v, _mm512_set1_ps(86.0f), 0b1110); }
  // e - 1 where v <= 0, v elsewhere (NaN included).
  static Reg elu_select(Reg v, Reg e) {
    return _mm512_mask_sub_ps(v, _mm512_cmp_ps_mask(v, _mm512_setzero_ps(), _CMP_LE_OQ), e, _mm512_set1_ps(1.0f));
  }
};

}  // namespace
}  // namespace ho2::detail

#include "gemm_narrow.hpp"
#include "layer_norm_vector.hpp"
#include "gemm_shallow.hpp"
#include "gemm_tile.hpp"

namespace ho2::detail {

static_assert(Avx512Tile::kLanes == Avx512::kLanes);

void Avx512Tile::run(const TileCall& call) { run_tile<Avx512, kMr, kMrTail>(call); }
float Avx512Tile::sum_lanes(const float* partial) { return Avx512::sum_lanes(Avx512::load(partial)); }

}  // namespace ho2::detail

#pragma GCC pop_options

namespace ho2::detail {
namespace {
bool cpu_has_avx512() { return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"); }
}  // namespace

const FloatKernels kAvx512Kernels{"avx512",
                                  "AVX-512 F and DQ",
                                  &cpu_has_avx512,
                                  &packed_gemm<Avx512Tile>,
                                  &narrow_gemm<Avx512>,
                                  &shallow_gemm<Avx512>,
                                  &elu_entries<Avx512>,
                                  &tanh_entries<Avx512>,
                                  &layer_norm_block<Avx512>};

}  // namespace ho2::detail
