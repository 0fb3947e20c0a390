// BLIS's typed API (bli_sgemm, general strides) for bench_gemm (bench_gemm.hpp). Its
// own names, not the BLAS ones, which OpenBLAS in the same program also defines.
#include "bench_gemm.hpp"

#if HO2_BENCH_HAS_BLIS
#include <blis.h>

namespace ho2::bench {
namespace {

const char* arch() { return bli_arch_string(bli_arch_query_id()); }

bool uses_avx512() {
  const arch_t id = bli_arch_query_id();
  return id == BLIS_ARCH_SKX || id == BLIS_ARCH_KNL;
}

void set_threads(int threads) { bli_thread_set_num_threads(threads); }

// Row-major: a row stride of ld and a column stride of 1 (swapped for a transpose,
// which BLIS applies itself).
void run(const Sgemm& p) {
  float one = 1.0f, zero = 0.0f;
  bli_sgemm(p.trans_a ? BLIS_TRANSPOSE : BLIS_NO_TRANSPOSE, p.trans_b ? BLIS_TRANSPOSE : BLIS_NO_TRANSPOSE, p.m, p.n,
            p.k, &one, const_cast<float*>(p.a), p.lda, 1, const_cast<float*>(p.b), p.ldb, 1, &zero, p.c, p.ldc, 1);
}

}  // namespace

const GemmLibrary* blis_library() {
  static const GemmLibrary library{"blis", &arch, &uses_avx512, &set_threads, &run};
  return &library;
}

}  // namespace ho2::bench
#else
const ho2::bench::GemmLibrary* ho2::bench::blis_library() { return nullptr; }
#endif
