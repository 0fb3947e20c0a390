// The tape's matrix product (ho2/ad/gemm.hpp): the single-precision packed, narrow and
// shallow kernels and the Eigen path against double-precision products, on shapes that
// hit every edge of the 12 x 32 (AVX-512) and 6 x 16 (AVX2) register tiles and the 256-deep blocking, with and without transposes,
// accumulating or starting from a bias row or matrix, on strided views; thread-count
// independence; the product ops wired through it.
#include "ho2/ad/ad.hpp"
#include "ho2/ad/gemm.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace ho2 {
namespace {

using detail::Op;

struct Shape {
  int m, n, k;
};

// Products from tiny (Eigen path) to multi-block (packed path, m and n not multiples
// of the tile, depth not a multiple of the block), and outputs narrower than a vector
// (narrow kernel: every output count's row group and its remainder rows, depths below,
// at and past one vector, rows past a 16-row block), and depths below 4 with wide
// outputs (shallow kernel: depths of 1, 2 and 3, whole row groups and rows left over,
// blocks of four vectors, single vectors and a partial one).
const Shape kShapes[] = {{1, 1, 1},    {3, 5, 7},     {12, 32, 256}, {37, 45, 300},  {64, 16, 64},
                         {13, 33, 513}, {256, 256, 256}, {300, 3, 256}, {5, 200, 90}, {17, 1, 16},
                         {131, 2, 33},  {50, 4, 257},  {9, 7, 15},    {23, 11, 100}, {40, 15, 48},
                         {27, 40, 70},  {33, 100, 1},  {70, 256, 3},  {9, 48, 2},    {1, 17, 3}};

Matrix random_float(Rng& rng, int rows, int cols) {
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = float(2.0 * rng.uniform() - 1.0);
  return m;
}

// Stored operand of op(X) with shape rows x cols: X itself, or its transpose.
Matrix stored(Rng& rng, Op op, int rows, int cols) {
  return op == Op::kNone ? random_float(rng, rows, cols) : random_float(rng, cols, rows);
}

MatrixD applied(const Matrix& x, Op op) {
  const MatrixD d = x.cast<double>();
  return op == Op::kNone ? d : MatrixD(d.transpose());
}

TEST_CASE("gemm equals the double-precision product for every shape, transpose and mode") {
  Rng rng(3);
  for (const Shape s : kShapes) {
    for (Op op_a : {Op::kNone, Op::kTranspose}) {
      for (Op op_b : {Op::kNone, Op::kTranspose}) {
        for (int mode : {0, 1, 2, 3}) {  // c = product, c += product, c = bias row / bias matrix + product
          const bool accumulate = mode == 1;
          CAPTURE(s.m);
          CAPTURE(s.n);
          CAPTURE(s.k);
          CAPTURE(int(op_a));
          CAPTURE(int(op_b));
          CAPTURE(mode);
          const Matrix a = stored(rng, op_a, s.m, s.k);
          const Matrix b = stored(rng, op_b, s.k, s.n);
          const Matrix bias = random_float(rng, mode == 3 ? s.m : 1, s.n);
          Matrix c = random_float(rng, s.m, s.n);
          MatrixD expected = applied(a, op_a) * applied(b, op_b);
          if (mode == 1) expected += c.cast<double>();
          if (mode == 2) expected.rowwise() += bias.cast<double>().row(0);
          if (mode == 3) expected += bias.cast<double>();
          detail::gemm(detail::view(a), op_a, detail::view(b), op_b, detail::view(c), accumulate,
                       mode >= 2 ? bias.data() : nullptr, detail::Epilogue::kNone, mode == 3 ? s.n : 0);
          // float rounding of k products of numbers in [-1, 1]
          const double tolerance = 1e-6 * (s.k + 1);
          CHECK((c.cast<double>() - expected).cwiseAbs().maxCoeff() <= tolerance);
        }
      }
    }
  }
}

TEST_CASE("gemm reads and writes strided blocks without touching what lies beside them") {
  Rng rng(5);
  {
    // B of whole 32-column panels, read in place: a 64-column block of a wider matrix.
    const Matrix a = random_float(rng, 40, 50), b = random_float(rng, 50, 100);
    Matrix c(40, 64);
    const detail::MatrixView<const float> bv{b.data() + 7, 50, 64, b.cols()};
    detail::gemm(detail::view(a), Op::kNone, bv, Op::kNone, detail::view(c), false);
    const MatrixD expected = a.cast<double>() * b.middleCols(7, 64).cast<double>();
    CHECK((c.cast<double>() - expected).cwiseAbs().maxCoeff() <= 1e-6 * 51);
  }
  {
    // Whole strips of an untransposed A are read in place, except where its rows are
    // 4 KiB apart (then packed): both layouts give the same bits, over two depth blocks,
    // for 12-row and 8-row strips (28 rows: one of 12, two of 8) and a partial one (30).
    for (int m : {28, 30}) {
      CAPTURE(m);
      const Matrix wide = random_float(rng, m, 1024), b = random_float(rng, 300, 64);
      const Matrix compact = wide.leftCols(300);
      Matrix in_place(m, 64), packed(m, 64);
      detail::gemm(detail::view(compact), Op::kNone, detail::view(b), Op::kNone, detail::view(in_place), false);
      const detail::MatrixView<const float> av{wide.data(), m, 300, wide.cols()};
      detail::gemm(av, Op::kNone, detail::view(b), Op::kNone, detail::view(packed), false);
      CHECK(in_place == packed);
      const MatrixD expected = compact.cast<double>() * b.cast<double>();
      CHECK((packed.cast<double>() - expected).cwiseAbs().maxCoeff() <= 1e-6 * 301);
    }
  }
  const Matrix a = random_float(rng, 50, 300);  // op(A) = its left 280 columns
  const Matrix b = random_float(rng, 280, 70);
  Matrix c = random_float(rng, 60, 90);  // the product goes to rows 4..53, columns 0..69
  const Matrix before = c;
  const detail::MatrixView<const float> av{a.data(), 50, 280, a.cols()};
  const detail::MatrixView<float> cv{c.data() + 4 * c.cols(), 50, 70, c.cols()};
  detail::gemm(av, Op::kNone, detail::view(b), Op::kNone, cv, true);
  const MatrixD expected = before.block(4, 0, 50, 70).cast<double>() +
                           a.leftCols(280).cast<double>() * b.cast<double>();
  CHECK((c.block(4, 0, 50, 70).cast<double>() - expected).cwiseAbs().maxCoeff() <= 1e-6 * 281);
  CHECK(c.rightCols(20) == before.rightCols(20));
  CHECK(c.topRows(4) == before.topRows(4));
  CHECK(c.bottomRows(6) == before.bottomRows(6));
}

TEST_CASE("gemm gives bit-identical results with one and with two threads") {
  Rng rng(9);
  // 5170 rows end in a partial 12-row strip, 5164 in two 8-row strips.
  const std::pair<Op, int> cases[] = {{Op::kNone, 5170}, {Op::kTranspose, 5170}, {Op::kNone, 5164}};
  for (const auto& [op_a, m] : cases) {
    // n x depth: B packed, B read in place, a narrow output, a shallow product (past
    // the two-thread threshold)
    for (const auto& [n, k] : {std::pair{260, 300}, {256, 300}, {3, 300}, {320, 3}}) {
      CAPTURE(int(op_a));
      CAPTURE(m);
      CAPTURE(n);
      const Matrix a = stored(rng, op_a, m, k);
      const Matrix b = random_float(rng, k, n);
      Matrix one(m, n), two(m, n);
      set_num_threads(1);
      detail::gemm(detail::view(a), op_a, detail::view(b), Op::kNone, detail::view(one), false);
      set_num_threads(2);
      detail::gemm(detail::view(a), op_a, detail::view(b), Op::kNone, detail::view(two), false);
      set_num_threads(1);
      CHECK(one == two);
    }
  }
}

TEST_CASE("gemm rejects operands whose shapes do not match") {
  const Matrix a(4, 5), b(6, 3);
  Matrix c(4, 3);
  CHECK_THROWS_AS(detail::gemm(detail::view(a), Op::kNone, detail::view(b), Op::kNone, detail::view(c), false),
                  std::invalid_argument);
}

// matmul and linear in float (the packed kernel at these sizes) against the same ops
// in double (Eigen): values and every gradient.
TEST_CASE("float matmul and linear agree with double values and gradients") {
  Rng rng(11);
  const Matrix x = random_float(rng, 200, 70), w = random_float(rng, 70, 96);
  const Matrix g = random_float(rng, 200, 96);
  for (int bias_rows : {0, 1, 200}) {  // matmul, linear with a bias row, linear with a bias matrix
    CAPTURE(bias_rows);
    const bool with_bias = bias_rows > 0;
    const Matrix bias = random_float(rng, std::max(bias_rows, 1), 96);
    Parameter px{"x", x, Matrix::Zero(200, 70)}, pw{"w", w, Matrix::Zero(70, 96)},
        pb{"b", bias, Matrix::Zero(bias.rows(), 96)};
    ParameterD dx{"x", x.cast<double>(), MatrixD::Zero(200, 70)}, dw{"w", w.cast<double>(), MatrixD::Zero(70, 96)},
        db{"b", bias.cast<double>(), MatrixD::Zero(bias.rows(), 96)};
    Tape tape;
    TapeD tape_d;
    const Var y = with_bias ? linear(tape.param(px), tape.param(pw), tape.param(pb)) : matmul(tape.param(px), tape.param(pw));
    const VarD y_d = with_bias ? linear(tape_d.param(dx), tape_d.param(dw), tape_d.param(db))
                               : matmul(tape_d.param(dx), tape_d.param(dw));
    const Matrix value = tape.value(y);
    CHECK((value.cast<double>() - tape_d.value(y_d)).cwiseAbs().maxCoeff() <= 1e-4);
    tape.backward(sum(y * tape.constant(g)));
    tape_d.backward(sum(y_d * tape_d.constant(g.cast<double>())));
    CHECK((px.grad.cast<double>() - dx.grad).cwiseAbs().maxCoeff() <= 1e-4);
    CHECK((pw.grad.cast<double>() - dw.grad).cwiseAbs().maxCoeff() <= 1e-3);
    if (with_bias) CHECK((pb.grad.cast<double>() - db.grad).cwiseAbs().maxCoeff() <= 1e-3);
  }
}

// The fused ELU epilogue (packed path here, 301 rows x 97 columns over a 513-deep
// product, so the epilogue waits for the last depth block and meets partial tiles;
// the elu op's entry count is not a multiple of a vector, so its scalar tail is
// covered too) against the separate ops in float: same values bit for bit, gradients
// to rounding.
TEST_CASE("float linear_elu equals elu(linear) in values and gradients") {
  Rng rng(12);
  // out x depth: the packed kernel's epilogue, the narrow kernel's, the shallow one's
  for (const auto& [out, depth] : {std::pair{97, 513}, {5, 513}, {40, 3}}) {
    CAPTURE(out);
    const Matrix x = random_float(rng, 301, depth), w = random_float(rng, depth, out),
                 bias = random_float(rng, 1, out);
    const Matrix g = random_float(rng, 301, out);
    Parameter px{"x", x, Matrix::Zero(301, depth)}, pw{"w", w, Matrix::Zero(depth, out)},
        pb{"b", bias, Matrix::Zero(1, out)};
    Parameter qx = px, qw = pw, qb = pb;
    Tape fused_tape, plain_tape;
    const Var fused = linear_elu(fused_tape.param(px), fused_tape.param(pw), fused_tape.param(pb));
    const Var plain = elu(linear(plain_tape.param(qx), plain_tape.param(qw), plain_tape.param(qb)));
    CHECK((fused_tape.value(fused) - plain_tape.value(plain)).cwiseAbs().maxCoeff() == 0.0f);
    CHECK((fused_tape.value(fused).array() < 0.0f).any());  // both branches of elu exercised
    fused_tape.backward(sum(fused * fused_tape.constant(g)));
    plain_tape.backward(sum(plain * plain_tape.constant(g)));
    CHECK((px.grad - qx.grad).cwiseAbs().maxCoeff() <= 1e-4f);
    CHECK((pw.grad - qw.grad).cwiseAbs().maxCoeff() <= 1e-3f);
    CHECK((pb.grad - qb.grad).cwiseAbs().maxCoeff() <= 1e-4f);
  }
}

// linear_elu_head (the output layer reduced in the product's store, the hidden layer
// never written) against multi_head_linear(linear_elu(...)) without gradients: in
// float bit for bit where the packed kernel runs (a partial tile, two depth blocks so
// the reduction waits for the last, a bias matrix, one head or three interleaved),
// to rounding on the other paths (a hidden layer narrower than a vector, double);
// with gradients it is the two ops (same values and parameter gradients); bad heads
// throw.
template <class T>
void check_linear_elu_head(int m, int n, int k, int heads, bool bias_matrix, bool exact) {
  CAPTURE(m);
  CAPTURE(n);
  CAPTURE(k);
  CAPTURE(heads);
  CAPTURE(bias_matrix);
  Rng rng(14);
  using M = MatrixT<T>;
  const M x = random_float(rng, m, k).cast<T>(), w = (random_float(rng, k, n) * 0.2f).cast<T>();
  const M b = random_float(rng, bias_matrix ? m : 1, n).cast<T>();
  const M hw = random_float(rng, heads * n, 1).cast<T>(), hb = random_float(rng, heads, 1).cast<T>();
  std::vector<int> head(static_cast<std::size_t>(m));
  for (int r = 0; r < m; ++r) head[std::size_t(r)] = (r * 7) % heads;
  BasicTape<T> fused_tape, plain_tape;
  fused_tape.set_requires_grad(false);
  plain_tape.set_requires_grad(false);
  const auto fused = linear_elu_head(fused_tape.constant(x), fused_tape.constant(w), fused_tape.constant(b),
                                     fused_tape.constant(hw), fused_tape.constant(hb), std::span<const int>(head));
  const auto plain = multi_head_linear(linear_elu(plain_tape.constant(x), plain_tape.constant(w), plain_tape.constant(b)),
                                       plain_tape.constant(hw), plain_tape.constant(hb), std::span<const int>(head));
  CHECK(fused_tape.size() == 6);  // five leaves and one node: the hidden layer is not a node
  const double error = (fused_tape.value(fused) - plain_tape.value(plain)).template cast<double>().cwiseAbs().maxCoeff();
  // The fused head sums each row like the kernel set's narrow kernel does; Eigen's
  // product of the hidden layer by the head column sums in another order.
  const double scale = std::max(1.0, double(plain_tape.value(plain).cwiseAbs().maxCoeff()));
  if (exact && std::string(detail::gemm_kernels()) != "eigen")
    CHECK(error == 0.0);
  else
    CHECK(error <= 1e-5 * scale);
  CHECK(plain_tape.value(plain).col(0).maxCoeff() - plain_tape.value(plain).col(0).minCoeff() > 1e-2);
}

TEST_CASE("linear_elu_head equals the elu layer and the head as two ops") {
  for (int heads : {1, 3}) {
    check_linear_elu_head<float>(37, 45, 300, heads, false, true);
    check_linear_elu_head<float>(100, 256, 256, heads, true, true);
    check_linear_elu_head<float>(13, 33, 513, heads, false, true);
    check_linear_elu_head<float>(20, 7, 30, heads, false, false);
    check_linear_elu_head<double>(37, 45, 300, heads, true, false);
  }
  // With gradients: the same values and parameter gradients as the two ops.
  Rng rng(15);
  const Matrix x = random_float(rng, 30, 40), w = random_float(rng, 40, 20), b = random_float(rng, 1, 20);
  const Matrix hw = random_float(rng, 40, 1), hb = random_float(rng, 2, 1);
  const std::vector<int> head{0, 1, 1, 0, 1, 0, 0, 1, 1, 1, 0, 0, 1, 0, 1, 0, 1, 1, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 1, 1};
  Parameter pw{"w", w, Matrix::Zero(40, 20)}, ph{"h", hw, Matrix::Zero(40, 1)};
  Parameter qw = pw, qh = ph;
  Tape fused_tape, plain_tape;
  const Var fused = linear_elu_head(fused_tape.constant(x), fused_tape.param(pw), fused_tape.constant(b),
                                    fused_tape.param(ph), fused_tape.constant(hb), std::span<const int>(head));
  const Var plain = multi_head_linear(linear_elu(plain_tape.constant(x), plain_tape.param(qw), plain_tape.constant(b)),
                                      plain_tape.param(qh), plain_tape.constant(hb), std::span<const int>(head));
  CHECK(fused_tape.value(fused) == plain_tape.value(plain));
  fused_tape.backward(sum(fused));
  plain_tape.backward(sum(plain));
  CHECK(pw.grad == qw.grad);
  CHECK(ph.grad == qh.grad);
  Tape tape;
  tape.set_requires_grad(false);
  const std::vector<int> bad(30, 2);
  CHECK_THROWS_AS(linear_elu_head(tape.constant(x), tape.constant(w), tape.constant(b), tape.constant(hw),
                                  tape.constant(hb), std::span<const int>(bad)),
                  std::invalid_argument);
  CHECK_THROWS_AS(linear_elu_head(tape.constant(x), tape.constant(w), tape.constant(b), tape.constant(x),
                                  tape.constant(hb), std::span<const int>(head)),
                  std::invalid_argument);
}

// multi_head_linear in float (its products through the tape's gemm: narrow outputs
// here) against the same op in double: values and every gradient, rows of three
// heads interleaved so the grouped copies are exercised, and rows of one head in place.
TEST_CASE("float multi_head_linear agrees with double values and gradients") {
  Rng rng(13);
  const int rows = 90, in = 40, out = 3, heads = 3;
  for (bool interleaved : {true, false}) {
    CAPTURE(interleaved);
    std::vector<int> head(rows);
    for (int r = 0; r < rows; ++r) head[std::size_t(r)] = interleaved ? r % heads : 0;
    const Matrix x = random_float(rng, rows, in), w = random_float(rng, heads * in, out);
    const Matrix bias = random_float(rng, heads, out), g = random_float(rng, rows, out);
    Parameter px{"x", x, Matrix::Zero(rows, in)}, pw{"w", w, Matrix::Zero(heads * in, out)},
        pb{"b", bias, Matrix::Zero(heads, out)};
    ParameterD dx{"x", x.cast<double>(), MatrixD::Zero(rows, in)},
        dw{"w", w.cast<double>(), MatrixD::Zero(heads * in, out)}, db{"b", bias.cast<double>(), MatrixD::Zero(heads, out)};
    Tape tape;
    TapeD tape_d;
    const Var y = multi_head_linear(tape.param(px), tape.param(pw), tape.param(pb), std::span<const int>(head));
    const VarD y_d = multi_head_linear(tape_d.param(dx), tape_d.param(dw), tape_d.param(db), std::span<const int>(head));
    CHECK((tape.value(y).cast<double>() - tape_d.value(y_d)).cwiseAbs().maxCoeff() <= 1e-5);
    tape.backward(sum(y * tape.constant(g)));
    tape_d.backward(sum(y_d * tape_d.constant(g.cast<double>())));
    CHECK((px.grad.cast<double>() - dx.grad).cwiseAbs().maxCoeff() <= 1e-5);
    CHECK((pw.grad.cast<double>() - dw.grad).cwiseAbs().maxCoeff() <= 1e-4);
    CHECK((pb.grad.cast<double>() - db.grad).cwiseAbs().maxCoeff() <= 1e-4);
    if (!interleaved) CHECK(pw.grad.bottomRows(2 * in).isZero());  // heads without rows get nothing
  }
}

}  // namespace
}  // namespace ho2

namespace ho2 {
namespace {

// The single-precision elu (its own exponential with the AVX-512 and AVX2 kernels,
// elu_vector.hpp) against double precision, from below float's exp range to large
// positive values: a positive v comes back unchanged, a negative one within 2^-24 of
// expm1(v) (half an ulp of the -1 it approaches) with those kernels and within 2^-23
// through Eigen's exponential (without FMA, as in a portable build, it is off by up
// to 1.04 * 2^-24), and -inf, inf and NaN are handled (-1, inf, NaN). Values are dense in [-2, 0), where the exponential's
// table and polynomial do their work.
TEST_CASE("float elu is accurate over the whole range and keeps inf and NaN") {
  std::vector<float> v;
  for (double e = -12; e <= 3; e += 0.01) {
    v.push_back(float(std::pow(10.0, e)));
    v.push_back(-float(std::pow(10.0, e)));
  }
  for (float x = -2.0f; x < 0.0f; x += 1.0f / 4096.0f) v.push_back(x);
  for (float s : {0.0f, -0.0f, -85.9f, -86.1f, -87.3f, -88.8f, -103.9f, -104.1f, -200.0f, -1e30f}) v.push_back(s);
  const Eigen::Index n = Eigen::Index(v.size());
  Tape tape;
  tape.set_requires_grad(false);
  const Matrix& y = tape.value(elu(tape.constant(Eigen::Map<const Matrix>(v.data(), 1, n))));
  const double bound = std::ldexp(1.0, std::string(detail::gemm_kernels()) != "eigen" ? -24 : -23);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = v[std::size_t(i)];
    const double exact = x > 0 ? x : std::expm1(x);
    CAPTURE(x);
    if (x > 0)
      CHECK(y(0, i) == v[std::size_t(i)]);
    else
      CHECK(std::abs(double(y(0, i)) - exact) <= bound);
  }
  const float special[] = {-INFINITY, INFINITY, NAN};
  const Matrix& s = tape.value(elu(tape.constant(Eigen::Map<const Matrix>(special, 1, 3))));
  CHECK(s(0, 0) == -1.0f);
  CHECK(s(0, 1) == INFINITY);
  CHECK(std::isnan(s(0, 2)));
}

// The single-precision tanh (tanh_vector.hpp with the AVX-512 and AVX2 kernels, the
// tanh op's and layer_norm_tanh's; Eigen's with the Eigen kernels) against double
// precision over the whole range: within 5 x 2^-24 of tanh(v) relative (the rational
// reaches 4.5 x 2^-24 here, Eigen's 4.3), exact for tiny v, +-1 for +-inf and
// NaN for NaN; dense on [0, 1], where the quotient does most of its work, and around
// the clamp at 9.
TEST_CASE("float tanh is accurate over the whole range and keeps inf and NaN") {
  std::vector<float> v;
  for (double e = -30; e <= 2; e += 0.01) {
    v.push_back(float(std::pow(10.0, e)));
    v.push_back(-float(std::pow(10.0, e)));
  }
  for (float x = 0.0f; x < 1.0f; x += 1.0f / 65536.0f) v.push_back(x);
  for (float x = 8.9f; x < 9.1f; x += 1.0f / 65536.0f) v.push_back(x);
  for (float s : {1e-30f, 1e-10f, 1e30f}) v.push_back(s);
  const Eigen::Index n = Eigen::Index(v.size());
  Tape tape;
  tape.set_requires_grad(false);
  const Matrix& y = tape.value(tanh(tape.constant(Eigen::Map<const Matrix>(v.data(), 1, n))));
  double worst = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x = v[std::size_t(i)], exact = std::tanh(x);
    CAPTURE(x);
    if (std::abs(x) < 1e-4) CHECK(y(0, i) == v[std::size_t(i)]);
    if (x == 0) continue;
    worst = std::max(worst, std::abs(double(y(0, i)) - exact) / std::abs(exact));
  }
  MESSAGE("largest relative error ", worst, " (", worst / std::ldexp(1.0, -24), " x 2^-24)");
  CHECK(worst <= 5 * std::ldexp(1.0, -24));
  const float special[] = {-INFINITY, INFINITY, NAN};
  const Matrix& s = tape.value(tanh(tape.constant(Eigen::Map<const Matrix>(special, 1, 3))));
  CHECK(s(0, 0) == -1.0f);
  CHECK(s(0, 1) == 1.0f);
  CHECK(std::isnan(s(0, 2)));
}

}  // namespace
}  // namespace ho2
