// conv2d and conv2d_elu: im2col of the whole batch into the node's aux (rows: every
// output pixel of every image; columns: its kernel x kernel x channels patch), one
// product with the filters, the bias and activation applied as it is stored. The
// product's (N * pixels) x filters result is, row-major, exactly the N x (pixels *
// filters) output, so it is written in place.
#include <algorithm>
#include <stdexcept>
#include <string>

#include "elu_gradient.hpp"
#include "ho2/ad/gemm.hpp"
#include "ho2/ad/ops.hpp"
#include "ho2/ad/parallel.hpp"

namespace ho2 {
namespace {

using detail::MatrixView;
using detail::Op;
using detail::view;

std::vector<int> encode(const Conv2dShape& s) {
  return {s.height, s.width, s.channels, s.kernel, s.stride, s.padding};
}

Conv2dShape decode(const std::vector<int>& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

// Calls f(patch offset, source pixel offset or -1 for padding) for every kernel entry
// of output pixel (i, j): the offsets are in values, channels apart.
template <class F>
void for_each_tap(const Conv2dShape& s, int i, int j, F&& f) {
  for (int ki = 0; ki < s.kernel; ++ki) {
    const int y = i * s.stride - s.padding + ki;
    for (int kj = 0; kj < s.kernel; ++kj) {
      const int x = j * s.stride - s.padding + kj;
      const bool inside = y >= 0 && y < s.height && x >= 0 && x < s.width;
      f((ki * s.kernel + kj) * s.channels, inside ? (y * s.width + x) * s.channels : -1);
    }
  }
}

// Output pixel (i, j)'s patch: each kernel row is one contiguous run of the image
// (kernel x channels values) between the zeros of any padding, copied at once.
template <class T>
void copy_patch(const T* image, const Conv2dShape& s, int i, int j, T* patch) {
  const int k = s.kernel, c = s.channels, x0 = j * s.stride - s.padding;
  const int lo = std::clamp(-x0, 0, k), hi = std::clamp(s.width - x0, lo, k);  // kernel columns inside
  for (int ki = 0; ki < k; ++ki, patch += k * c) {
    const int y = i * s.stride - s.padding + ki;
    if (y < 0 || y >= s.height) {
      std::fill_n(patch, k * c, T(0));
      continue;
    }
    std::fill_n(patch, lo * c, T(0));
    std::copy_n(image + (y * s.width + x0 + lo) * c, (hi - lo) * c, patch + lo * c);
    std::fill_n(patch + hi * c, (k - hi) * c, T(0));
  }
}

template <class T>
void im2col(const MatrixT<T>& images, const Conv2dShape& s, MatrixT<T>& cols) {
  const int oh = s.out_height(), ow = s.out_width(), c = s.channels;
  const Eigen::Index patch = Eigen::Index(s.kernel) * s.kernel * c;
  cols.resize(images.rows() * oh * ow, patch);
  parallel_rows(images.rows(), patch * oh * ow, [&](Eigen::Index begin, Eigen::Index count) {
    for (Eigen::Index n = begin; n < begin + count; ++n) {
      const T* image = images.data() + n * images.cols();
      for (int i = 0; i < oh; ++i)
        for (int j = 0; j < ow; ++j) copy_patch(image, s, i, j, cols.data() + ((n * oh + i) * ow + j) * patch);
    }
  });
}

// The adjoint of im2col: every patch entry's gradient added to the pixel it came from.
template <class T>
void col2im_add(const MatrixT<T>& cols, const Conv2dShape& s, MatrixT<T>& images) {
  const int oh = s.out_height(), ow = s.out_width(), c = s.channels;
  const Eigen::Index patch = cols.cols();
  parallel_rows(images.rows(), patch * oh * ow, [&](Eigen::Index begin, Eigen::Index count) {
    for (Eigen::Index n = begin; n < begin + count; ++n) {
      T* image = images.data() + n * images.cols();
      for (int i = 0; i < oh; ++i)
        for (int j = 0; j < ow; ++j) {
          const T* row = cols.data() + ((n * oh + i) * ow + j) * patch;
          for_each_tap(s, i, j, [&](int to, int from) {
            if (from < 0) return;
            for (int k = 0; k < c; ++k) image[from + k] += row[to + k];
          });
        }
    }
  });
}

// Gradients of the convolution for the gradient g at its pre-activation output:
// dW += cols^T g, db += column sums of g, dx += col2im(g W^T), g viewed as
// (N * pixels) x filters.
template <class T>
void convolution_backward(BasicTape<T>& tape, TapeNode<T>& n, const MatrixT<T>& g) {
  const Conv2dShape s = decode(n.index);
  const int x = n.inputs[0], w = n.inputs[1], b = n.inputs[2];
  const MatrixT<T>& wv = tape.value(w);
  const MatrixView<const T> grad{g.data(), n.aux.rows(), wv.cols(), wv.cols()};
  bool first = false;
  if (tape.node(w).requires_grad) {
    MatrixT<T>& gw = tape.grad_buffer(w, first);
    detail::gemm(view(n.aux), Op::kTranspose, grad, Op::kNone, view(gw), !first);
  }
  if (tape.node(b).requires_grad)
    tape.grad_buffer(b) += Eigen::Map<const MatrixT<T>>(g.data(), n.aux.rows(), wv.cols()).colwise().sum();
  if (tape.node(x).requires_grad) {
    n.aux3.resize(n.aux.rows(), n.aux.cols());
    detail::gemm(grad, Op::kNone, view(wv), Op::kTranspose, view(n.aux3), false);
    col2im_add(n.aux3, s, tape.grad_buffer(x));
  }
}

template <class T>
void conv2d_backward(BasicTape<T>& tape, int id) {
  TapeNode<T>& n = tape.node(id);
  convolution_backward(tape, n, n.grad);
}

// y = elu(v) keeps only y: aux2 gets the gradient at the pre-activation (aux holds
// the columns).
template <class T>
void conv2d_elu_backward(BasicTape<T>& tape, int id) {
  TapeNode<T>& n = tape.node(id);
  detail::elu_input_gradient(n, n.aux2);
  convolution_backward(tape, n, n.aux2);
}

template <class T>
void check_convolution(const BasicTape<T>& tape, BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, const Conv2dShape& s,
                       const char* name) {
  const auto fail = [&](const std::string& what) { throw std::invalid_argument(std::string("ad: ") + name + ": " + what); };
  if (w.tape != x.tape || b.tape != x.tape) fail("Vars on different tapes");
  if (s.height < 1 || s.width < 1 || s.channels < 1 || s.kernel < 1 || s.stride < 1 || s.padding < 0)
    fail("image sizes, channels, kernel and stride must be positive and padding non-negative");
  if (s.kernel > s.height + 2 * s.padding || s.kernel > s.width + 2 * s.padding) fail("kernel larger than the padded image");
  if (tape.value(x.id).cols() != Eigen::Index(s.height) * s.width * s.channels)
    fail("x must have height * width * channels columns");
  const MatrixT<T>& wv = tape.value(w.id);
  if (wv.rows() != Eigen::Index(s.kernel) * s.kernel * s.channels) fail("w must have kernel * kernel * channels rows");
  const MatrixT<T>& bv = tape.value(b.id);
  if (bv.rows() != 1 || bv.cols() != wv.cols()) fail("b must be 1 x cols(w)");
}

template <class T>
BasicVar<T> convolve(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, const Conv2dShape& s, detail::Epilogue epilogue,
                     BackwardFn<T> backward, const char* name) {
  BasicTape<T>& tape = *x.tape;
  check_convolution(tape, x, w, b, s, name);
  const MatrixT<T>& xv = tape.value(x.id);
  const MatrixT<T>& wv = tape.value(w.id);
  TapeNode<T>& n = tape.push_node(backward, {x.id, w.id, b.id});
  n.index = encode(s);
  im2col(xv, s, n.aux);
  const Eigen::Index filters = wv.cols();
  n.value.resize(xv.rows(), Eigen::Index(s.out_height()) * s.out_width() * filters);
  detail::gemm(view(n.aux), Op::kNone, view(wv), Op::kNone, MatrixView<T>{n.value.data(), n.aux.rows(), filters, filters},
               false, tape.value(b.id).data(), epilogue, 0);
  return tape.last();
}

}  // namespace

template <class T>
BasicVar<T> conv2d(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, const Conv2dShape& shape) {
  return convolve(x, w, b, shape, detail::Epilogue::kNone, &conv2d_backward<T>, "conv2d");
}

template <class T>
BasicVar<T> conv2d_elu(BasicVar<T> x, BasicVar<T> w, BasicVar<T> b, const Conv2dShape& shape) {
  return convolve(x, w, b, shape, detail::Epilogue::kElu, &conv2d_elu_backward<T>, "conv2d_elu");
}

#define HO2_INSTANTIATE(T)                                                                   \
  template BasicVar<T> conv2d(BasicVar<T>, BasicVar<T>, BasicVar<T>, const Conv2dShape&); \
  template BasicVar<T> conv2d_elu(BasicVar<T>, BasicVar<T>, BasicVar<T>, const Conv2dShape&);
HO2_INSTANTIATE(float)
HO2_INSTANTIATE(double)
#undef HO2_INSTANTIATE

}  // namespace ho2
