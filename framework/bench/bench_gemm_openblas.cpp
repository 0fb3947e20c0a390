// OpenBLAS's cblas_sgemm for bench_gemm (bench_gemm.hpp).
#include "bench_gemm.hpp"

#if HO2_BENCH_HAS_OPENBLAS
#include <cblas.h>

#include <cstring>
#include <initializer_list>

namespace ho2::bench {
namespace {

const char* corename() { return openblas_get_corename(); }

// OpenBLAS 0.3.21's AVX-512 kernels are its Intel AVX-512 cores'.
bool uses_avx512() {
  const char* core = openblas_get_corename();
  for (const char* avx512_core : {"SkylakeX", "Cooperlake", "SapphireRapids"})
    if (std::strstr(core, avx512_core) != nullptr) return true;
  return false;
}

void run(const Sgemm& p) {
  cblas_sgemm(CblasRowMajor, p.trans_a ? CblasTrans : CblasNoTrans, p.trans_b ? CblasTrans : CblasNoTrans, p.m, p.n,
              p.k, 1.0f, p.a, p.lda, p.b, p.ldb, 0.0f, p.c, p.ldc);
}

}  // namespace

const GemmLibrary* openblas_library() {
  static const GemmLibrary library{"openblas", &corename, &uses_avx512, &openblas_set_num_threads, &run};
  return &library;
}

}  // namespace ho2::bench
#else
const ho2::bench::GemmLibrary* ho2::bench::openblas_library() { return nullptr; }
#endif
