#pragma once
// oneDNN's convolution at the conv torso shapes of bench_autodiff
// (bench_conv_onednn.cpp), when the build found oneDNN (libdnnl-dev).
#include <optional>

namespace ho2::bench {

// Images per second of the torso's forward (`train`: forward + backward) at `batch`
// images and `threads` OpenMP threads; nullopt without oneDNN.
std::optional<double> onednn_conv_images_per_s(int batch, bool train, int threads);

}  // namespace ho2::bench
