// conv2d and conv2d_elu: the batch in chunks of images, each chunk im2col'ed (rows:
// every output pixel of every image; columns: its kernel x kernel x channels patch)
// and multiplied with the filters, the bias and activation applied as the product is
// stored. A chunk's (images * pixels) x filters result is, row-major, exactly its
// images' rows of the N x (pixels * filters) output, so it is written in place. The
// backward recomputes the columns chunk by chunk: a node keeps only its output,
// where a whole batch's columns would be kernel^2 / stride^2 times its input.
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

// The columns of one chunk: at most this many values (32 MB in float), which keeps
// thousands of rows in each product.
constexpr Eigen::Index kChunkValues = Eigen::Index(1) << 23;

// Calls f(first image, images) for consecutive chunks of a batch of `images`.
template <class F>
void for_each_chunk(Eigen::Index images, const Conv2dShape& s, F&& f) {
  const Eigen::Index per_image = Eigen::Index(s.out_height()) * s.out_width() * s.kernel * s.kernel * s.channels;
  const Eigen::Index chunk = std::max<Eigen::Index>(1, kChunkValues / per_image);
  for (Eigen::Index first = 0; first < images; first += chunk) f(first, std::min(chunk, images - first));
}

// The calling thread's column buffers (0: the patches, 1: their gradient), reused by
// every conv node and step, so no chunk pays for fresh pages.
template <class T>
MatrixT<T>& columns_buffer(int use) {
  thread_local MatrixT<T> buffers[2];
  return buffers[use];
}

// The columns of images first .. first + count - 1.
template <class T>
void im2col(const MatrixT<T>& images, const Conv2dShape& s, Eigen::Index first, Eigen::Index count, MatrixT<T>& cols) {
  const int oh = s.out_height(), ow = s.out_width(), c = s.channels;
  const Eigen::Index patch = Eigen::Index(s.kernel) * s.kernel * c;
  cols.resize(count * oh * ow, patch);
  parallel_rows(count, patch * oh * ow, [&](Eigen::Index begin, Eigen::Index n_images) {
    for (Eigen::Index n = begin; n < begin + n_images; ++n) {
      const T* image = images.data() + (first + n) * images.cols();
      for (int i = 0; i < oh; ++i)
        for (int j = 0; j < ow; ++j) copy_patch(image, s, i, j, cols.data() + ((n * oh + i) * ow + j) * patch);
    }
  });
}

// The adjoint of im2col: every patch entry's gradient added to the pixel of image
// first + n it came from.
template <class T>
void col2im_add(const MatrixT<T>& cols, const Conv2dShape& s, Eigen::Index first, Eigen::Index count, MatrixT<T>& images) {
  const int oh = s.out_height(), ow = s.out_width(), c = s.channels;
  const Eigen::Index patch = cols.cols();
  parallel_rows(count, patch * oh * ow, [&](Eigen::Index begin, Eigen::Index n_images) {
    for (Eigen::Index n = begin; n < begin + n_images; ++n) {
      T* image = images.data() + (first + n) * images.cols();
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

// Gradients of the convolution for the gradient g at its pre-activation output,
// g viewed as (N * pixels) x filters and taken a chunk of images at a time:
// dW += cols^T g, dx += col2im(g W^T); db += the column sums of g.
template <class T>
void convolution_backward(BasicTape<T>& tape, TapeNode<T>& n, const MatrixT<T>& g) {
  const Conv2dShape s = decode(n.index);
  const int x = n.inputs[0], w = n.inputs[1], b = n.inputs[2];
  const MatrixT<T>& xv = tape.value(x);
  const MatrixT<T>& wv = tape.value(w);
  const Eigen::Index filters = wv.cols(), pixels = Eigen::Index(s.out_height()) * s.out_width();
  if (tape.node(b).requires_grad)
    tape.grad_buffer(b) += Eigen::Map<const MatrixT<T>>(g.data(), xv.rows() * pixels, filters).colwise().sum();
  bool fresh = false;
  MatrixT<T>* gw = tape.node(w).requires_grad ? &tape.grad_buffer(w, fresh) : nullptr;
  MatrixT<T>* gx = tape.node(x).requires_grad ? &tape.grad_buffer(x) : nullptr;
  MatrixT<T>& cols = columns_buffer<T>(0);
  MatrixT<T>& grad_cols = columns_buffer<T>(1);
  for_each_chunk(xv.rows(), s, [&](Eigen::Index first, Eigen::Index count) {
    const MatrixView<const T> grad{g.data() + first * pixels * filters, count * pixels, filters, filters};
    if (gw) {
      im2col(xv, s, first, count, cols);
      detail::gemm(view(cols), Op::kTranspose, grad, Op::kNone, view(*gw), !fresh || first > 0);
    }
    if (gx) {
      grad_cols.resize(count * pixels, wv.rows());
      detail::gemm(grad, Op::kNone, view(wv), Op::kTranspose, view(grad_cols), false);
      col2im_add(grad_cols, s, first, count, *gx);
    }
  });
}

template <class T>
void conv2d_backward(BasicTape<T>& tape, int id) {
  TapeNode<T>& n = tape.node(id);
  convolution_backward(tape, n, n.grad);
}

// y = elu(v) keeps only y: aux2 gets the gradient at the pre-activation.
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
  const Eigen::Index filters = wv.cols(), pixels = Eigen::Index(s.out_height()) * s.out_width();
  n.value.resize(xv.rows(), pixels * filters);
  MatrixT<T>& cols = columns_buffer<T>(0);
  for_each_chunk(xv.rows(), s, [&](Eigen::Index first, Eigen::Index count) {
    im2col(xv, s, first, count, cols);
    const MatrixView<T> out{n.value.data() + first * pixels * filters, count * pixels, filters, filters};
    detail::gemm(view(cols), Op::kNone, view(wv), Op::kNone, out, false, tape.value(b.id).data(), epilogue, 0);
  });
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
