// oneDNN's convolution at bench_autodiff's conv torso shapes (the HO2 paper's pixel
// torso, B.2: 64x64x3 images, [128, 64, 64] channels, kernels 4, 3, 3, stride 2, elu,
// batch 256), the images in the channels-last layout ho2's conv2d uses (nhwc) and
// the filters in whatever layout oneDNN picks. Forward: each conv with the elu fused
// as a post-op (forward_inference). Train: forward_training conv + elu, then elu
// backward, the filters' and biases' gradients, and the input gradient of every layer
// but the first (the images are constants, as in bench_autodiff). Threads through
// OpenMP (omp_set_num_threads).
#include "bench_conv_onednn.hpp"

#if HO2_BENCH_HAS_ONEDNN
#include <omp.h>

#include <chrono>
#include <cstring>
#include <oneapi/dnnl/dnnl.hpp>
#include <unordered_map>
#include <vector>

namespace ho2::bench {
namespace {

using dnnl::algorithm;
using dnnl::memory;
using dnnl::prop_kind;
using Args = std::unordered_map<int, memory>;
using Tag = memory::format_tag;
constexpr auto kF32 = memory::data_type::f32;

struct LayerShape {
  int channels, size, filters, kernel;
  int out() const { return (size - kernel) / 2 + 1; }
};
constexpr LayerShape kLayers[] = {{3, 64, 128, 4}, {128, 31, 64, 3}, {64, 15, 64, 3}};

memory filled(const memory::desc& md, const dnnl::engine& engine, float value) {
  memory m(md, engine);
  auto* p = static_cast<float*>(m.get_data_handle());
  for (std::size_t i = 0; i < md.get_size() / sizeof(float); ++i) p[i] = value * static_cast<float>(i % 7 - 3);
  return m;
}

// The primitives of one step and their arguments, run in order on one stream.
struct Net {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  std::vector<std::pair<dnnl::primitive, Args>> steps;
  void run() {
    for (auto& [primitive, args] : steps) primitive.execute(stream, args);
    stream.wait();
  }
};

memory::desc image_md(int batch, int channels, int size) { return {{batch, channels, size, size}, kF32, Tag::nhwc}; }

void build(Net& net, int batch, bool train) {
  const dnnl::engine& e = net.engine;
  memory input = filled(image_md(batch, 3, 64), e, 0.01f);
  struct Saved {
    memory src, weights, dst, activated;
    dnnl::convolution_forward::primitive_desc conv;
    dnnl::eltwise_forward::primitive_desc elu;
  };
  std::vector<Saved> saved;
  for (const LayerShape& l : kLayers) {
    const memory::desc src = image_md(batch, l.channels, l.size), dst = image_md(batch, l.filters, l.out());
    const memory::desc weights({l.filters, l.channels, l.kernel, l.kernel}, kF32, Tag::any), bias({l.filters}, kF32, Tag::a);
    dnnl::primitive_attr attr;
    if (!train) {
      dnnl::post_ops ops;
      ops.append_eltwise(1.f, algorithm::eltwise_elu, 1.f, 0.f);
      attr.set_post_ops(ops);
    }
    const dnnl::convolution_forward::primitive_desc conv(
        {train ? prop_kind::forward_training : prop_kind::forward_inference, algorithm::convolution_direct, src,
         weights, bias, dst, {2, 2}, {0, 0}, {0, 0}},
        attr, e);
    Saved s{input, filled(conv.weights_desc(), e, 0.01f), memory(dst, e), memory(dst, e), conv, {}};
    net.steps.push_back({dnnl::convolution_forward(conv), Args{{DNNL_ARG_SRC, s.src}, {DNNL_ARG_WEIGHTS, s.weights},
                                                                {DNNL_ARG_BIAS, filled(bias, e, 0.f)},
                                                                {DNNL_ARG_DST, s.dst}}});
    if (train) {
      s.elu = dnnl::eltwise_forward::primitive_desc(
          {prop_kind::forward_training, algorithm::eltwise_elu_use_dst_for_bwd, dst, 1.f, 0.f}, e);
      net.steps.push_back({dnnl::eltwise_forward(s.elu), Args{{DNNL_ARG_SRC, s.dst}, {DNNL_ARG_DST, s.activated}}});
      input = s.activated;
    } else {
      input = s.dst;
    }
    saved.push_back(s);
  }
  if (!train) return;
  memory diff = filled(saved.back().activated.get_desc(), e, 0.001f);  // d sum(out * W) / d out = W
  for (int i = static_cast<int>(saved.size()) - 1; i >= 0; --i) {
    const Saved& s = saved[static_cast<std::size_t>(i)];
    const LayerShape& l = kLayers[i];
    const memory::desc dst = s.dst.get_desc();
    const dnnl::eltwise_backward::primitive_desc elu_back(
        {algorithm::eltwise_elu_use_dst_for_bwd, dst, dst, 1.f, 0.f}, e, s.elu);
    memory pre(dst, e);
    net.steps.push_back({dnnl::eltwise_backward(elu_back),
                         Args{{DNNL_ARG_DST, s.activated}, {DNNL_ARG_DIFF_DST, diff}, {DNNL_ARG_DIFF_SRC, pre}}});
    const memory::desc src = s.src.get_desc(), bias({l.filters}, kF32, Tag::a);
    // The backward primitives choose their own filter layouts (`any`): with the
    // forward's, oneDNN 2.6 falls back to its reference kernels.
    const memory::desc any_weights({l.filters, l.channels, l.kernel, l.kernel}, kF32, Tag::any);
    const dnnl::convolution_backward_weights::primitive_desc weights_back(
        {algorithm::convolution_direct, src, any_weights, bias, dst, {2, 2}, {0, 0}, {0, 0}}, e, s.conv);
    net.steps.push_back({dnnl::convolution_backward_weights(weights_back),
                         Args{{DNNL_ARG_SRC, s.src}, {DNNL_ARG_DIFF_DST, pre},
                              {DNNL_ARG_DIFF_WEIGHTS, memory(weights_back.diff_weights_desc(), e)},
                              {DNNL_ARG_DIFF_BIAS, memory(bias, e)}}});
    if (i == 0) break;
    const dnnl::convolution_backward_data::primitive_desc data_back(
        {algorithm::convolution_direct, src, any_weights, dst, {2, 2}, {0, 0}, {0, 0}}, e, s.conv);
    memory diff_src(src, e), weights = s.weights;
    if (data_back.weights_desc() != s.conv.weights_desc()) {  // a reorder per step, as a framework would
      weights = memory(data_back.weights_desc(), e);
      net.steps.push_back({dnnl::reorder(s.weights, weights), Args{{DNNL_ARG_FROM, s.weights}, {DNNL_ARG_TO, weights}}});
    }
    net.steps.push_back({dnnl::convolution_backward_data(data_back),
                         Args{{DNNL_ARG_DIFF_DST, pre}, {DNNL_ARG_WEIGHTS, weights}, {DNNL_ARG_DIFF_SRC, diff_src}}});
    diff = diff_src;
  }
}

}  // namespace

std::optional<double> onednn_conv_images_per_s(int batch, bool train, int threads) {
  omp_set_num_threads(threads);
  Net net;
  build(net, batch, train);
  net.run();  // warm-up
  using Clock = std::chrono::steady_clock;
  int calls = 0;
  double elapsed = 0;
  const auto start = Clock::now();
  while (calls < 3 || elapsed < 3.0) {
    net.run();
    ++calls;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return batch * calls / elapsed;
}

}  // namespace ho2::bench
#else
std::optional<double> ho2::bench::onednn_conv_images_per_s(int, bool, int) { return std::nullopt; }
#endif
