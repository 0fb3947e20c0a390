#pragma once
// The convolutional torso of an image input (HO2 paper, B.2: three layers of
// [128, 64, 64] channels, kernels 4, 3, 3, stride 2, shared by all algorithms):
// conv2d + elu per layer, no padding, then the flattened features. The dense layer
// that follows is the first layer of the MLP torso the features go on to (with the
// float observation groups beside them).
#include <string>
#include <vector>

#include "ho2/ad/ops.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/rng.hpp"

namespace ho2 {

struct ConvTorsoSpec {
  std::vector<int> channels = {128, 64, 64};  // output channels of each layer
  std::vector<int> kernels = {4, 3, 3};       // square kernel size of each layer
  std::vector<int> strides = {2, 2, 2};
};

// Layers "<name>.<i>.weight" ((kernel * kernel * in channels) x channels) and
// "<name>.<i>.bias" (1 x channels), weights uniform in +-1/sqrt(fan_in).
template <class T>
class BasicConvTorso {
 public:
  // Throws std::invalid_argument when the lists differ in length or are empty, or an
  // image of height x width is too small for the layers.
  BasicConvTorso(BasicParameterSet<T>& params, const std::string& name, int height, int width, int channels,
                 const ConvTorsoSpec& spec, Rng& rng);
  // N x height*width*channels images (channels last, one per row) -> N x out().
  BasicVar<T> operator()(BasicVar<T> images) const;
  int out() const { return out_; }

 private:
  std::vector<Conv2dShape> shapes_;
  std::vector<BasicParameter<T>*> weights_, biases_;
  int out_ = 0;
};

extern template class BasicConvTorso<float>;
extern template class BasicConvTorso<double>;

}  // namespace ho2
