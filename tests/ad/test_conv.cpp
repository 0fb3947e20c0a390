// conv2d and conv2d_elu: finite-difference gradients in double on shapes with and
// without padding and stride, values against a direct loop over pixels, kernel
// entries and channels (float and double, the float path through the project's
// kernels), the fused activation against elu(conv2d), the torso shapes of the HO2
// paper's pixel tasks (appendix B.2), a batch of several im2col chunks against its
// images one at a time, and shape errors.
#include "gradcheck.hpp"

#include <cmath>
#include <stdexcept>

namespace ho2 {
namespace {

using Inputs = std::span<const VarD>;

struct ConvCase {
  Conv2dShape shape;
  int batch, filters;
};

const ConvCase kCases[] = {
    {{5, 6, 2, 3, 1, 0}, 2, 3},  // no stride, no padding, non-square image
    {{7, 7, 3, 4, 2, 1}, 3, 2},  // the paper's first-layer kernel with padding
    {{6, 5, 1, 2, 2, 0}, 2, 4},  // stride equal to the kernel
    {{4, 4, 2, 3, 2, 2}, 1, 2},  // padding as large as the kernel reach
};

// The convolution as its definition reads, one output entry at a time.
template <class T>
MatrixT<T> direct_conv(const MatrixT<T>& x, const MatrixT<T>& w, const MatrixT<T>& b, const Conv2dShape& s) {
  const int oh = s.out_height(), ow = s.out_width(), f = static_cast<int>(w.cols());
  MatrixT<T> out(x.rows(), oh * ow * f);
  for (Eigen::Index n = 0; n < x.rows(); ++n)
    for (int i = 0; i < oh; ++i)
      for (int j = 0; j < ow; ++j)
        for (int o = 0; o < f; ++o) {
          double sum = b(0, o);
          for (int ki = 0; ki < s.kernel; ++ki)
            for (int kj = 0; kj < s.kernel; ++kj)
              for (int c = 0; c < s.channels; ++c) {
                const int y = i * s.stride - s.padding + ki, xx = j * s.stride - s.padding + kj;
                if (y < 0 || y >= s.height || xx < 0 || xx >= s.width) continue;
                sum += static_cast<double>(x(n, (y * s.width + xx) * s.channels + c)) *
                       static_cast<double>(w((ki * s.kernel + kj) * s.channels + c, o));
              }
          out(n, (i * ow + j) * f + o) = static_cast<T>(sum);
        }
  return out;
}

std::vector<MatrixD> conv_inputs(Rng& rng, const ConvCase& c) {
  const Conv2dShape& s = c.shape;
  return {random_matrix(rng, c.batch, s.height * s.width * s.channels),
          random_matrix(rng, s.kernel * s.kernel * s.channels, c.filters), random_matrix(rng, 1, c.filters)};
}

}  // namespace

TEST_CASE("conv2d and conv2d_elu: gradients of input, filters and bias") {
  Rng rng(21);
  for (const ConvCase& c : kCases) {
    const Conv2dShape s = c.shape;
    check_gradients("conv2d", conv_inputs(rng, c), [s](TapeD&, Inputs v) { return conv2d(v[0], v[1], v[2], s); });
    check_gradients("conv2d_elu", conv_inputs(rng, c), [s](TapeD&, Inputs v) { return conv2d_elu(v[0], v[1], v[2], s); });
    // Two convolutions stacked: the first one's input gradient goes through col2im.
    const Conv2dShape second{s.out_height(), s.out_width(), c.filters, 1, 1, 0};
    check_gradients("conv2d twice", [&] {
      std::vector<MatrixD> in = conv_inputs(rng, c);
      in.push_back(random_matrix(rng, c.filters, 2));
      in.push_back(random_matrix(rng, 1, 2));
      return in;
    }(), [s, second](TapeD&, Inputs v) { return conv2d(conv2d_elu(v[0], v[1], v[2], s), v[3], v[4], second); });
  }
}

TEST_CASE("conv2d values equal the direct loop, in double and in float") {
  Rng rng(22);
  for (const ConvCase& c : kCases) {
    const std::vector<MatrixD> in = conv_inputs(rng, c);
    TapeD td;
    const MatrixD reference = direct_conv(in[0], in[1], in[2], c.shape);
    const MatrixD got = td.value(conv2d(td.constant(in[0]), td.constant(in[1]), td.constant(in[2]), c.shape));
    CHECK((got - reference).cwiseAbs().maxCoeff() < 1e-12);
    Tape tf;
    const Matrix x = in[0].cast<float>(), w = in[1].cast<float>(), b = in[2].cast<float>();
    const Matrix gotf = tf.value(conv2d(tf.constant(x), tf.constant(w), tf.constant(b), c.shape));
    CHECK((gotf - direct_conv(x, w, b, c.shape)).cwiseAbs().maxCoeff() < 1e-5f);
    const MatrixD fused = td.value(conv2d_elu(td.constant(in[0]), td.constant(in[1]), td.constant(in[2]), c.shape));
    const MatrixD unfused = td.value(elu(td.constant(reference)));
    CHECK((fused - unfused).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("the HO2 paper's pixel torso: 64x64x3 through kernels 4, 3, 3 at stride 2") {
  // Appendix B.2: 3 layers of [128, 64, 64] channels, kernels 4, 3, 3, stride 2.
  const Conv2dShape first{64, 64, 3, 4, 2, 0};
  CHECK(first.out_height() == 31);
  const Conv2dShape second{31, 31, 128, 3, 2, 0};
  CHECK(second.out_height() == 15);
  const Conv2dShape third{15, 15, 64, 3, 2, 0};
  CHECK(third.out_height() == 7);
  Rng rng(23);
  Tape tape;
  const Var x = tape.constant(random_matrix(rng, 2, 64 * 64 * 3).cast<float>());
  const Var h1 = conv2d_elu(x, tape.constant(random_matrix(rng, 48, 128).cast<float>() * 0.1f),
                            tape.constant(Matrix::Zero(1, 128)), first);
  const Var h2 = conv2d_elu(h1, tape.constant(random_matrix(rng, 9 * 128, 64).cast<float>() * 0.05f),
                            tape.constant(Matrix::Zero(1, 64)), second);
  const Var h3 = conv2d_elu(h2, tape.constant(random_matrix(rng, 9 * 64, 64).cast<float>() * 0.05f),
                            tape.constant(Matrix::Zero(1, 64)), third);
  CHECK(tape.value(h3).rows() == 2);
  CHECK(tape.value(h3).cols() == 7 * 7 * 64);
  CHECK(tape.value(h3).allFinite());
}

namespace {

// Gradients (input, filters, bias) of sum(conv2d_elu(x, w, b) .* weights) in float.
struct ConvGradients {
  Matrix value, dx, dw, db;
};
ConvGradients conv_gradients(const Matrix& x, const Matrix& w, const Matrix& b, const Matrix& weights,
                             const Conv2dShape& s) {
  Parameter px{"x", x, Matrix::Zero(x.rows(), x.cols())}, pw{"w", w, Matrix::Zero(w.rows(), w.cols())},
      pb{"b", b, Matrix::Zero(b.rows(), b.cols())};
  Tape tape;
  const Var out = conv2d_elu(tape.param(px), tape.param(pw), tape.param(pb), s);
  tape.backward(sum(out * tape.constant(weights)));
  return {tape.value(out), px.grad, pw.grad, pb.grad};
}

}  // namespace

TEST_CASE("conv2d_elu over a batch of several im2col chunks equals it image by image") {
  // B.2's second layer: 259 200 column values per image, so 70 images take three
  // chunks (32, 32, 6); one image alone takes one.
  const Conv2dShape s{31, 31, 128, 3, 2, 0};
  const int batch = 70, filters = 4;
  Rng rng(24);
  const Matrix x = random_matrix(rng, batch, 31 * 31 * 128).cast<float>();
  const Matrix w = (random_matrix(rng, 9 * 128, filters) * 0.05).cast<float>();
  const Matrix b = random_matrix(rng, 1, filters).cast<float>();
  const Matrix weights = random_matrix(rng, batch, 15 * 15 * filters).cast<float>();
  const ConvGradients whole = conv_gradients(x, w, b, weights, s);
  Matrix dw = Matrix::Zero(w.rows(), w.cols()), db = Matrix::Zero(1, filters);
  for (int n = 0; n < batch; ++n) {
    const ConvGradients one = conv_gradients(x.row(n), w, b, weights.row(n), s);
    CHECK((whole.value.row(n) - one.value).cwiseAbs().maxCoeff() < 1e-5f);
    CHECK((whole.dx.row(n) - one.dx).cwiseAbs().maxCoeff() < 1e-5f);
    dw += one.dw;
    db += one.db;
  }
  CHECK((whole.dw - dw).cwiseAbs().maxCoeff() < 1e-3f * std::max(1.0f, dw.cwiseAbs().maxCoeff()));
  CHECK((whole.db - db).cwiseAbs().maxCoeff() < 1e-3f * std::max(1.0f, db.cwiseAbs().maxCoeff()));
}

TEST_CASE("conv2d: shape errors") {
  TapeD t;
  const Conv2dShape s{4, 4, 2, 3, 1, 0};
  const VarD x = t.constant(MatrixD::Ones(2, 32)), w = t.constant(MatrixD::Ones(18, 3)), b = t.constant(MatrixD::Ones(1, 3));
  CHECK_NOTHROW(conv2d(x, w, b, s));
  CHECK_THROWS_AS(conv2d(t.constant(MatrixD::Ones(2, 31)), w, b, s), std::invalid_argument);
  CHECK_THROWS_AS(conv2d(x, t.constant(MatrixD::Ones(17, 3)), b, s), std::invalid_argument);
  CHECK_THROWS_AS(conv2d(x, w, t.constant(MatrixD::Ones(1, 2)), s), std::invalid_argument);
  CHECK_THROWS_AS(conv2d(x, w, b, Conv2dShape{4, 4, 2, 5, 1, 0}), std::invalid_argument);
  CHECK_THROWS_AS(conv2d(x, w, b, Conv2dShape{4, 4, 2, 3, 0, 0}), std::invalid_argument);
  CHECK_THROWS_AS(conv2d(x, w, b, Conv2dShape{4, 4, 2, 3, 1, -1}), std::invalid_argument);
}

}  // namespace ho2
