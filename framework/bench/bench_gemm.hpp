#pragma once
// The packaged single-precision GEMMs bench_gemm compares ho2's kernels with, each
// behind the same small interface, in a file of its own (bench_gemm_<name>.cpp: the
// libraries' headers declare the same BLAS names and cannot share a file).

namespace ho2::bench {

// Row-major C = op(A) op(B), C m x n, op(A) m x k, op(B) k x n; a transposed
// operand is stored as op's transpose; lda, ldb, ldc are the stored row distances.
struct Sgemm {
  bool trans_a, trans_b;
  int m, n, k;
  const float* a;
  int lda;
  const float* b;
  int ldb;
  float* c;
  int ldc;
};

struct GemmLibrary {
  const char* name;
  // The kernels the library chose on this CPU (its own name for them) and whether
  // they are AVX-512 ones, which sets the peak its rates are compared with.
  const char* (*kernels)();
  bool (*uses_avx512)();
  void (*set_threads)(int threads);
  void (*run)(const Sgemm& product);
};

// Each is null when CMake did not find the library (bench_gemm then names its
// Debian package).
const GemmLibrary* openblas_library();  // libopenblas-dev, pthreads build
const GemmLibrary* blis_library();      // libblis-dev, OpenMP build
const GemmLibrary* onednn_library();    // libdnnl-dev

}  // namespace ho2::bench
