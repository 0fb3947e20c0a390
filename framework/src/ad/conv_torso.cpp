#include "ho2/ad/conv_torso.hpp"

#include <stdexcept>

#include "ho2/ad/modules.hpp"

namespace ho2 {

template <class T>
BasicConvTorso<T>::BasicConvTorso(BasicParameterSet<T>& params, const std::string& name, int height, int width,
                                  int channels, const ConvTorsoSpec& spec, Rng& rng) {
  const std::size_t layers = spec.channels.size();
  if (layers == 0 || spec.kernels.size() != layers || spec.strides.size() != layers)
    throw std::invalid_argument(name + ": conv channels, kernels and strides need one entry per layer (" +
                                std::to_string(spec.channels.size()) + ", " + std::to_string(spec.kernels.size()) +
                                ", " + std::to_string(spec.strides.size()) + " given)");
  Conv2dShape shape{height, width, channels, 1, 1, 0};
  for (std::size_t i = 0; i < layers; ++i) {
    shape.kernel = spec.kernels[i];
    shape.stride = spec.strides[i];
    if (shape.kernel < 1 || shape.stride < 1 || spec.channels[i] < 1 || shape.kernel > shape.height ||
        shape.kernel > shape.width)
      throw std::invalid_argument(name + ": layer " + std::to_string(i) + " (kernel " + std::to_string(shape.kernel) +
                                  ", stride " + std::to_string(shape.stride) + ") does not fit its " +
                                  std::to_string(shape.height) + "x" + std::to_string(shape.width) + " input");
    shapes_.push_back(shape);
    const std::string layer = name + "." + std::to_string(i);
    const int fan_in = shape.kernel * shape.kernel * shape.channels;
    BasicParameter<T>& w = params.add(layer + ".weight", fan_in, spec.channels[i]);
    init_uniform(w.value, fan_in, rng);
    weights_.push_back(&w);
    biases_.push_back(&params.add(layer + ".bias", 1, spec.channels[i]));
    shape = Conv2dShape{shape.out_height(), shape.out_width(), spec.channels[i], 1, 1, 0};
  }
  out_ = shape.height * shape.width * shape.channels;
}

template <class T>
BasicVar<T> BasicConvTorso<T>::operator()(BasicVar<T> images) const {
  BasicTape<T>& tape = *images.tape;
  for (std::size_t i = 0; i < shapes_.size(); ++i)
    images = conv2d_elu(images, tape.param(*weights_[i]), tape.param(*biases_[i]), shapes_[i]);
  return images;
}

template class BasicConvTorso<float>;
template class BasicConvTorso<double>;

}  // namespace ho2
