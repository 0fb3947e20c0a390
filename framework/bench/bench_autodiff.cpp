// Forward + backward throughput of the paper's policy torso (obs 64 -> 256 -> 256 -> 16,
// layer norm + tanh after the first layer, elu after the second) on the tape, next to
// plain Eigen products of exactly the same shapes. FLOPs count the matrix products
// only: per layer Y = X W, dW = X^T dY, dX = dY W^T, 2 m n k each. The input is a
// parameter so that the first layer's dX is computed as well and both sides do the
// same products. Then the HO2 paper's pixel torso (appendix B.2: 64x64x3 images, 3
// conv layers of [128, 64, 64] channels, kernels 4, 3, 3, stride 2, elu) at batch 256:
// images per second forward and forward + backward (conv_* keys), and with oneDNN
// its convolution at the same shapes (onednn_conv_* keys). Prints one
// "key value" line per figure.
#include "bench_conv_onednn.hpp"
#include "ho2/ad/ad.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kObs = 64;
const std::vector<int> kSizes = {256, 256, 16};
constexpr double kMinSeconds = 1.0;  // per measurement: stable figures within ~60 s total

double matmul_flops(int rows) {
  double flops = 0;
  int in = kObs;
  for (int out : kSizes) {
    flops += 3.0 * 2.0 * rows * in * out;
    in = out;
  }
  return flops;
}

// Runs step() at least 3 times and for at least kMinSeconds; returns seconds per call.
template <class F>
double time_per_call(F&& step) {
  step();  // warm-up: allocates the tape's buffers
  int calls = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  while (calls < 3 || elapsed < kMinSeconds) {
    step();
    ++calls;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return elapsed / calls;
}

double mlp_seconds(int rows) {
  ho2::Rng rng(1);
  ho2::ParameterSet params;
  ho2::Mlp mlp(params, "policy", kObs, kSizes, rng, {.layer_norm_tanh_first = true});
  ho2::Parameter input{"input", ho2::Matrix::Random(rows, kObs), ho2::Matrix::Zero(rows, kObs)};
  const ho2::Matrix weights = ho2::Matrix::Random(rows, kSizes.back());
  ho2::Tape tape;
  return time_per_call([&] {
    tape.clear();
    params.zero_grad();
    input.grad.setZero();
    const ho2::Var out = mlp(tape.param(input));
    tape.backward(ho2::sum(out * tape.constant(weights)));
  });
}

double gemm_seconds(int rows) {
  std::vector<ho2::Matrix> x, w, y, dy, dw, dx;
  int in = kObs;
  for (int out : kSizes) {
    x.push_back(ho2::Matrix::Random(rows, in));
    w.push_back(ho2::Matrix::Random(in, out));
    y.push_back(ho2::Matrix(rows, out));
    dy.push_back(ho2::Matrix::Random(rows, out));
    dw.push_back(ho2::Matrix(in, out));
    dx.push_back(ho2::Matrix(rows, in));
    in = out;
  }
  return time_per_call([&] {
    for (std::size_t l = 0; l < kSizes.size(); ++l) y[l].noalias() = x[l] * w[l];
    for (std::size_t l = kSizes.size(); l-- > 0;) {
      dw[l].noalias() = x[l].transpose() * dy[l];
      dx[l].noalias() = dy[l] * w[l].transpose();
    }
  });
}

// The pixel torso's forward (and, with `train`, backward) at `batch` images.
double conv_torso_seconds(int batch, bool train) {
  ho2::Rng rng(2);
  const ho2::Conv2dShape layers[] = {{64, 64, 3, 4, 2, 0}, {31, 31, 128, 3, 2, 0}, {15, 15, 64, 3, 2, 0}};
  const int filters[] = {128, 64, 64};
  ho2::ParameterSet params;
  std::vector<ho2::Parameter*> weights, biases;
  for (int l = 0; l < 3; ++l) {
    const ho2::Conv2dShape& s = layers[l];
    const int fan_in = s.kernel * s.kernel * s.channels;
    weights.push_back(&params.add("conv" + std::to_string(l) + ".weight", fan_in, filters[l]));
    weights.back()->value = ho2::Matrix::Random(fan_in, filters[l]) / std::sqrt(static_cast<float>(fan_in));
    biases.push_back(&params.add("conv" + std::to_string(l) + ".bias", 1, filters[l]));
  }
  const ho2::Matrix images = ho2::Matrix::Random(batch, 64 * 64 * 3);
  const ho2::Matrix out_weights = ho2::Matrix::Random(batch, 7 * 7 * 64);
  ho2::Tape tape;
  tape.set_requires_grad(train);
  return time_per_call([&] {
    tape.clear();
    params.zero_grad();
    ho2::Var h = tape.constant(images);
    for (int l = 0; l < 3; ++l) h = ho2::conv2d_elu(h, tape.param(*weights[l]), tape.param(*biases[l]), layers[l]);
    if (train) tape.backward(ho2::sum(h * tape.constant(out_weights)));
  });
}

}  // namespace

int main() {
  for (int rows : {2048, 40960}) {
    for (int threads : {1, 2}) {
      ho2::set_num_threads(threads);
      const double flops = matmul_flops(rows);
      const double mlp = flops / mlp_seconds(rows) * 1e-9;
      const double gemm = flops / gemm_seconds(rows) * 1e-9;
      std::printf("mlp_gflops_rows%d_t%d %.2f\n", rows, threads, mlp);
      std::printf("gemm_gflops_rows%d_t%d %.2f\n", rows, threads, gemm);
      std::printf("ratio_rows%d_t%d %.3f\n", rows, threads, mlp / gemm);
      std::fflush(stdout);
    }
  }
  constexpr int kConvBatch = 256;
  for (int threads : {1, 2}) {
    ho2::set_num_threads(threads);
    for (const bool train : {false, true}) {
      const char* what = train ? "train" : "forward";
      std::printf("conv_images_per_s_%s_t%d %.1f\n", what, threads, kConvBatch / conv_torso_seconds(kConvBatch, train));
      std::fflush(stdout);
      if (const auto rate = ho2::bench::onednn_conv_images_per_s(kConvBatch, train, threads))
        std::printf("onednn_conv_images_per_s_%s_t%d %.1f\n", what, threads, *rate);
      std::fflush(stdout);
    }
  }
  return 0;
}
