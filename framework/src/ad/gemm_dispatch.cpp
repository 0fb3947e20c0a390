// Which single-precision kernels this process runs (gemm_kernels.hpp: products, elu,
// tanh, layer norm rows): chosen once, on first use, from the CPU (libgcc's
// __builtin_cpu_supports, which also checks that the OS saves the vector registers),
// best first: AVX-512 F + DQ, AVX2 + FMA, Eigen's.
// HO2_KERNELS=eigen|avx2|avx512 forces a set (benchmarks compare them on one
// machine); a set the CPU lacks is refused, since its first instruction would kill
// the process with SIGILL.
#include "elu.hpp"
#include "gemm_kernels.hpp"
#include "layer_norm_rows.hpp"
#include "tanh.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace ho2::detail {
namespace {

bool runs_everywhere() { return true; }

const FloatKernels kEigenKernels{"eigen", "", &runs_everywhere, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};

const FloatKernels& choose_float_kernels() {
  __builtin_cpu_init();  // safe however early the first product runs
  const FloatKernels* const best_first[] = {&kAvx512Kernels, &kAvx2Kernels, &kEigenKernels};
  const char* forced = std::getenv("HO2_KERNELS");
  if (forced == nullptr || *forced == '\0') {
    for (const FloatKernels* kernels : best_first)
      if (kernels->cpu_has()) return *kernels;
  }
  for (const FloatKernels* kernels : best_first) {
    if (std::string(forced) != kernels->name) continue;
    if (kernels->cpu_has()) return *kernels;
    throw std::runtime_error(std::string("HO2_KERNELS=") + forced + ": this CPU lacks " + kernels->features);
  }
  throw std::runtime_error(std::string("HO2_KERNELS=") + forced + ": unknown kernels (expected eigen, avx2 or avx512)");
}

template <class T>
void eigen_elu(const T* x, T* y, Eigen::Index n) {
  using Entries = Eigen::Array<T, Eigen::Dynamic, 1>;
  Eigen::Map<Entries>(y, n) = Eigen::Map<const Entries>(x, n).unaryExpr(EluFunctor<T>{});
}

template <class T>
void eigen_tanh(const T* x, T* y, Eigen::Index n) {
  using Entries = Eigen::Array<T, Eigen::Dynamic, 1>;
  Eigen::Map<Entries>(y, n) = Eigen::Map<const Entries>(x, n).tanh();
}

}  // namespace

const FloatKernels& float_kernels() {
  static const FloatKernels& chosen = choose_float_kernels();
  return chosen;
}

const char* gemm_kernels() { return float_kernels().name; }

void elu(const float* x, float* y, Eigen::Index n) {
  const FloatKernels& kernels = float_kernels();
  if (kernels.elu != nullptr) return kernels.elu(x, y, n);
  eigen_elu(x, y, n);
}

void elu(const double* x, double* y, Eigen::Index n) { eigen_elu(x, y, n); }

void tanh(const float* x, float* y, Eigen::Index n) {
  const FloatKernels& kernels = float_kernels();
  if (kernels.tanh != nullptr) return kernels.tanh(x, y, n);
  eigen_tanh(x, y, n);
}

void tanh(const double* x, double* y, Eigen::Index n) { eigen_tanh(x, y, n); }

bool layer_norm_rows(const LayerNormBlock& block) {
  const FloatKernels& kernels = float_kernels();
  if (kernels.layer_norm == nullptr) return false;
  kernels.layer_norm(block);
  return true;
}

}  // namespace ho2::detail
