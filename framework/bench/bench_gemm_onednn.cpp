// oneDNN's dnnl_sgemm (row-major) for bench_gemm (bench_gemm.hpp); it threads through
// OpenMP, so omp_set_num_threads sets its count.
#include "bench_gemm.hpp"

#if HO2_BENCH_HAS_ONEDNN
#include <oneapi/dnnl/dnnl.h>
#include <oneapi/dnnl/dnnl_debug.h>
#include <omp.h>

namespace ho2::bench {
namespace {

const char* isa() { return dnnl_cpu_isa2str(dnnl_get_effective_cpu_isa()); }

bool uses_avx512() {
  return (dnnl_get_effective_cpu_isa() & dnnl_cpu_isa_avx512_core) == dnnl_cpu_isa_avx512_core;
}

void run(const Sgemm& p) {
  dnnl_sgemm(p.trans_a ? 'T' : 'N', p.trans_b ? 'T' : 'N', p.m, p.n, p.k, 1.0f, p.a, p.lda, p.b, p.ldb, 0.0f, p.c,
             p.ldc);
}

}  // namespace

const GemmLibrary* onednn_library() {
  static const GemmLibrary library{"onednn", &isa, &uses_avx512, &omp_set_num_threads, &run};
  return &library;
}

}  // namespace ho2::bench
#else
const ho2::bench::GemmLibrary* ho2::bench::onednn_library() { return nullptr; }
#endif
