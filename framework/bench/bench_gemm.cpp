// Single-precision GEMM rates on the learner's shapes (bench_learner's MPO / RHPO / HO2
// step at the HO2 paper's gym sizes): ho2's kernels (detail::gemm, the set this process
// runs: `HO2_KERNELS=eigen|avx2|avx512 bench_gemm` picks one) next to the packaged
// OpenBLAS, BLIS and oneDNN sgemm that CMake found, at one and two threads. Each rate is
// the best of kBatches batches of back-to-back calls on the same warm operands (the
// learner reuses its weights and activations the same way), as GFLOP/s (2 m n k per
// call) and as a fraction of the CPU's fp32 peak for the vector width the
// implementation runs: 2 FMA units x lanes (8 for AVX2, 16 for AVX-512) x 2 flops x
// the clock, with the clock measured by a chain of dependent integer adds (one per
// cycle) and the formula checked against a register-only FMA loop, both printed.
// `<impl>_<shape>_same_bits_t1_t2` is 1 where two threads gave the one-thread result
// bit for bit (the learner needs that, docs/architecture.md). `bench_gemm NAME...`
// runs only the implementations named (ho2, openblas, blis, onednn). Prints one
// "key value" per line.
#include "bench_gemm.hpp"
#include "elu.hpp"  // framework/src/ad: the elu of the unfused layer
#include "ho2/ad/ad.hpp"
#include "ho2/ad/gemm.hpp"
#include "ho2/threads.hpp"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using ho2::bench::GemmLibrary;
using ho2::bench::Sgemm;

// Many short batches: on a shared machine the best of them is the one no other
// process cut into.
constexpr int kBatches = 60;
constexpr double kBatchSeconds = 0.001;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Cycles per second: 100 dependent one-cycle adds per loop trip (the loop's own
// counter and branch run beside the chain), the fastest of 2000 samples of about
// 60 us, so that a sample the scheduler cut into does not count.
double measure_clock_hz() {
  constexpr long kTrips = 2'000;
  double best = 0;
  for (int sample = 0; sample < 2000; ++sample) {
    long x = 0;
    const auto start = Clock::now();
    for (long trip = 0; trip < kTrips; ++trip) {
      asm volatile(".rept 100\n\tadd $1, %0\n\t.endr" : "+r"(x));
    }
    best = std::max(best, 100.0 * double(kTrips) / seconds_since(start));
  }
  return best;
}

// Register-only FMA loops, one per vector width: `trips` trips of 12 independent FMAs
// (more than FMA latency x units in flight); each FMA kept by an empty asm.
constexpr int kLoopFmas = 12;
[[gnu::target("avx2,fma")]] void avx2_fmas(long trips) {
  __m256 acc[kLoopFmas];
  for (__m256& a : acc) a = _mm256_set1_ps(1.0f);
  const __m256 x = _mm256_set1_ps(0.999999f), y = _mm256_set1_ps(1e-7f);
  for (long trip = 0; trip < trips; ++trip)
#pragma GCC unroll 12
    for (__m256& a : acc) asm volatile("" : "+v"(a = _mm256_fmadd_ps(a, x, y)));
}
[[gnu::target("avx512f")]] void avx512_fmas(long trips) {
  __m512 acc[kLoopFmas];
  for (__m512& a : acc) a = _mm512_set1_ps(1.0f);
  const __m512 x = _mm512_set1_ps(0.999999f), y = _mm512_set1_ps(1e-7f);
  for (long trip = 0; trip < trips; ++trip)
#pragma GCC unroll 12
    for (__m512& a : acc) asm volatile("" : "+v"(a = _mm512_fmadd_ps(a, x, y)));
}

// Total FLOP/s of fmas(trips) run on `threads` threads at once: the fastest of 100
// samples of about 1 ms.
double fma_peak(void (*fmas)(long), int lanes, int threads) {
  constexpr long kTrips = 100'000;
  double best = 0;
  for (int sample = 0; sample < 100; ++sample) {
    double seconds = 0;
#pragma omp parallel num_threads(threads) reduction(max : seconds)
    {
      const auto start = Clock::now();
      fmas(kTrips);
      seconds = seconds_since(start);
    }
    best = std::max(best, double(threads) * kLoopFmas * double(kTrips) * lanes * 2.0 / seconds);
  }
  return best;
}

struct Shape {
  const char* name;
  bool trans_a, trans_b;
  int m, n, k;
  bool bias_elu = false;  // C = elu(op(A) op(B) + a bias row): the learner's linear_elu
};

// The learner's products (bench_learner, MPO at batch 256 x 20 action samples in
// blocks of 512 rows): a 256-256 torso layer forward, its input and weight gradients,
// and the narrow heads (3 action dimensions, the critic's scalar).
const Shape kShapes[] = {
    {"nn_512x256x256", false, false, 512, 256, 256},  // Y = X W, an E-step block
    {"nn_256x256x256", false, false, 256, 256, 256},  // Y = X W, a batch of 256
    {"nt_512x256x256", false, true, 512, 256, 256},   // dX = dY W^T
    {"tn_256x256x512", true, false, 256, 256, 512},   // dW = X^T dY over 512 rows
    {"nn_512x3x256", false, false, 512, 3, 256},      // a policy head
    {"nn_512x1x256", false, false, 512, 1, 256},      // the critic's output
    {"tn_256x3x512", true, false, 256, 3, 512},       // a head's dW
    {"nt_512x256x3", false, true, 512, 256, 3},       // a head's dX
    // linear_elu on an E-step block: ho2 adds the bias and applies the elu as it stores
    // each tile; a library's product is followed by one pass over C adding the bias
    // and applying ho2's elu row by row (while the row is in L1), the least an unfused
    // layer costs.
    {"nn_512x256x256_bias_elu", false, false, 512, 256, 256, true},
};

// Operands of one shape, stored as the transposes say, and its double-precision result
// (with the bias, before the elu).
struct Operands {
  ho2::Matrix a, b, c, bias;
  ho2::MatrixD expected;
  explicit Operands(const Shape& s) {
    ho2::Rng rng(7);
    auto random = [&](int rows, int cols) {
      ho2::Matrix m(rows, cols);
      for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = float(2.0 * rng.uniform() - 1.0);
      return m;
    };
    a = s.trans_a ? random(s.k, s.m) : random(s.m, s.k);
    b = s.trans_b ? random(s.n, s.k) : random(s.k, s.n);
    c = ho2::Matrix::Zero(s.m, s.n);
    bias = s.bias_elu ? random(1, s.n) : ho2::Matrix::Zero(1, s.n);
    const ho2::MatrixD ad = a.cast<double>(), bd = b.cast<double>();
    expected = (s.trans_a ? ho2::MatrixD(ad.transpose()) : ad) * (s.trans_b ? ho2::MatrixD(bd.transpose()) : bd);
    expected.rowwise() += bias.cast<double>().row(0);
  }
  // The largest difference of c from the expected result (through the elu where the
  // shape applies it).
  double error(bool elu_applied) const {
    const ho2::MatrixD e = elu_applied ? ho2::MatrixD((expected.array() > 0).select(expected, expected.array().exp() - 1))
                                       : expected;
    return (c.cast<double>() - e).cwiseAbs().maxCoeff();
  }
  Sgemm product(const Shape& s) {
    return {s.trans_a, s.trans_b, s.m, s.n, s.k, a.data(), int(a.cols()), b.data(), int(b.cols()), c.data(),
            int(c.cols())};
  }
};

// An implementation under test: a name for the keys, its peak's vector width, its
// thread count and its product, which with a bias (Shape::bias_elu) is ho2's fused
// linear_elu or a library's product followed by the bias and elu pass.
struct Implementation {
  std::string name;
  bool avx512;
  void (*set_threads)(int);
  const GemmLibrary* library;  // null: ho2's detail::gemm
};

void ho2_run(const Sgemm& p, const float* bias) {
  using ho2::detail::Op;
  const ho2::detail::MatrixView<const float> a{p.a, p.trans_a ? p.k : p.m, p.trans_a ? p.m : p.k, p.lda};
  const ho2::detail::MatrixView<const float> b{p.b, p.trans_b ? p.n : p.k, p.trans_b ? p.k : p.n, p.ldb};
  ho2::detail::gemm<float>(a, p.trans_a ? Op::kTranspose : Op::kNone, b, p.trans_b ? Op::kTranspose : Op::kNone,
                           {p.c, p.m, p.n, p.ldc}, false, bias,
                           bias != nullptr ? ho2::detail::Epilogue::kElu : ho2::detail::Epilogue::kNone);
}

void run(const Implementation& impl, const Sgemm& p, const float* bias) {
  if (impl.library == nullptr) return ho2_run(p, bias);
  impl.library->run(p);
  if (bias == nullptr) return;
  const Eigen::Map<const Eigen::RowVectorXf> bias_row(bias, p.n);
  for (int i = 0; i < p.m; ++i) {
    float* row = p.c + std::ptrdiff_t(i) * p.ldc;
    Eigen::Map<Eigen::RowVectorXf>(row, p.n) += bias_row;
    ho2::detail::elu(row, row, p.n);
  }
}

// Eigen's kernels in this build run the widest vectors it was compiled for.
bool eigen_uses_avx512() {
#if defined(__AVX512F__)
  return true;
#else
  return false;
#endif
}

// Seconds per call, the best batch of kBatches.
double best_seconds_per_call(const Implementation& impl, const Sgemm& p, const float* bias) {
  for (int i = 0; i < 3; ++i) run(impl, p, bias);
  int calls = 1;
  for (auto start = Clock::now(); seconds_since(start) < kBatchSeconds; calls *= 2)
    for (int i = 0; i < calls; ++i) run(impl, p, bias);
  double best = 1e30;
  for (int batch = 0; batch < kBatches; ++batch) {
    const auto start = Clock::now();
    for (int i = 0; i < calls; ++i) run(impl, p, bias);
    best = std::min(best, seconds_since(start) / calls);
  }
  return best;
}

bool wanted(const std::string& family, int argc, char** argv) {
  if (argc < 2) return true;
  for (int i = 1; i < argc; ++i)
    if (family == argv[i]) return true;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const bool has_avx512 = __builtin_cpu_supports("avx512f");
  const double clock_hz = measure_clock_hz();
  std::printf("clock_ghz %.3f\n", clock_hz * 1e-9);
  // The peak the fractions use, and the FMA loop it is checked against.
  auto peak_flops = [&](bool avx512, int threads) { return 2.0 * (avx512 ? 16 : 8) * 2.0 * clock_hz * threads; };
  for (int threads : {1, 2}) {
    const std::string t = "_t" + std::to_string(threads);
    std::printf("peak_avx2%s_gflops %.1f\n", t.c_str(), peak_flops(false, threads) * 1e-9);
    std::printf("fma_loop_avx2%s_gflops %.1f\n", t.c_str(), fma_peak(&avx2_fmas, 8, threads) * 1e-9);
    if (!has_avx512) continue;
    std::printf("peak_avx512%s_gflops %.1f\n", t.c_str(), peak_flops(true, threads) * 1e-9);
    std::printf("fma_loop_avx512%s_gflops %.1f\n", t.c_str(), fma_peak(&avx512_fmas, 16, threads) * 1e-9);
  }

  std::vector<Implementation> implementations;
  const std::string kernels = ho2::detail::gemm_kernels();
  if (wanted("ho2", argc, argv))
    implementations.push_back({"ho2_" + kernels, kernels == "avx512" || (kernels == "eigen" && eigen_uses_avx512()),
                               &ho2::set_num_threads, nullptr});
  const std::pair<const GemmLibrary*, const char*> libraries[] = {{ho2::bench::openblas_library(), "libopenblas-dev"},
                                                                  {ho2::bench::blis_library(), "libblis-dev"},
                                                                  {ho2::bench::onednn_library(), "libdnnl-dev"}};
  const char* const library_names[] = {"openblas", "blis", "onednn"};
  for (std::size_t i = 0; i < std::size(libraries); ++i) {
    const auto [library, package] = libraries[i];
    if (!wanted(library_names[i], argc, argv)) continue;
    if (library == nullptr) {
      std::fprintf(stderr, "%s: skipped, not found when bench_gemm was configured (apt-get install %s, then "
                           "reconfigure)\n", library_names[i], package);
      continue;
    }
    std::printf("%s_kernels %s\n", library->name, library->kernels());
    implementations.push_back({library->name, library->uses_avx512(), library->set_threads, library});
  }

  for (const Implementation& impl : implementations) {
    for (const Shape& shape : kShapes) {
      Operands operands(shape);
      const Sgemm product = operands.product(shape);
      ho2::Matrix one_thread;  // the learner needs the same bits at any thread count
      for (int threads : {1, 2}) {
        impl.set_threads(threads);
        const float* bias = shape.bias_elu ? operands.bias.data() : nullptr;
        const double seconds = best_seconds_per_call(impl, product, bias);
        const double error = operands.error(shape.bias_elu);
        if (!(error <= 1e-6 * (shape.k + 1))) {
          std::fprintf(stderr, "%s %s: off by %g from the double-precision product\n", impl.name.c_str(), shape.name,
                       error);
          return 1;
        }
        const double flops = 2.0 * shape.m * shape.n * shape.k / seconds;
        const std::string key = impl.name + "_" + shape.name + "_t" + std::to_string(threads);
        std::printf("%s_gflops %.1f\n", key.c_str(), flops * 1e-9);
        std::printf("%s_peak_fraction %.3f\n", key.c_str(), flops / peak_flops(impl.avx512, threads));
        if (threads == 1) one_thread = operands.c;
      }
      std::printf("%s_%s_same_bits_t1_t2 %d\n", impl.name.c_str(), shape.name, int(one_thread == operands.c));
    }
    impl.set_threads(1);
    // Library worker threads spin a while after their last call; let them stop before
    // the next implementation is timed.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  return 0;
}
