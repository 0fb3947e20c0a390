// Finite-difference checks of every tape op, plus forward-value and edge-case checks.
#include "gradcheck.hpp"

#include <cmath>
#include <limits>

namespace ho2 {
namespace {

using Inputs = std::span<const VarD>;

// Checks a unary op on every test shape with inputs drawn from [lo, hi).
void check_unary(const char* name, VarD (*op)(VarD), double lo, double hi) {
  Rng rng(7);
  for (auto [r, c] : test_shapes())
    check_gradients(name, {random_matrix(rng, r, c, lo, hi)}, [op](TapeD&, Inputs in) { return op(in[0]); });
}

TEST_CASE("unary ops: gradients") {
  check_unary("exp", &exp<double>, -2, 2);
  check_unary("log", &log<double>, 0.2, 3);
  check_unary("tanh", &tanh<double>, -2, 2);
  check_unary("elu", &elu<double>, -2, 2);
  check_unary("relu", &relu<double>, -2, 2);
  check_unary("softplus", &softplus<double>, -4, 4);
  check_unary("sigmoid", &sigmoid<double>, -4, 4);
  check_unary("log_sigmoid", &log_sigmoid<double>, -4, 4);
  check_unary("square", &square<double>, -2, 2);
  check_unary("sqrt", &sqrt<double>, 0.2, 3);
}

TEST_CASE("unary ops: values and stability") {
  TapeD tape;
  MatrixD x(1, 4);
  x << -800.0, -1.0, 1.0, 800.0;
  const VarD v = tape.constant(x);
  const MatrixD sp = tape.value(softplus(v));
  CHECK(sp(0, 0) == doctest::Approx(0.0));
  CHECK(sp(0, 1) == doctest::Approx(std::log1p(std::exp(-1.0))));
  CHECK(sp(0, 3) == doctest::Approx(800.0));
  const MatrixD ls = tape.value(log_sigmoid(v));
  CHECK(ls(0, 0) == doctest::Approx(-800.0));
  CHECK(std::isfinite(ls(0, 3)));
  const MatrixD e = tape.value(elu(v));
  CHECK(e(0, 1) == doctest::Approx(std::exp(-1.0) - 1.0));
  CHECK(e(0, 2) == doctest::Approx(1.0));
}

TEST_CASE("scalar ops and operators: gradients") {
  Rng rng(8);
  for (auto [r, c] : test_shapes()) {
    check_gradients("affine", {random_matrix(rng, r, c)}, [](TapeD&, Inputs in) { return affine(in[0], 2.5, -1.0); });
    check_gradients("scalar operators", {random_matrix(rng, r, c, 0.5, 2.0)}, [](TapeD&, Inputs in) {
      return (2.0 - in[0]) * 3.0 + in[0] / 4.0 - (-in[0]) + 1.0;
    });
  }
}

TEST_CASE("broadcasting binary ops: gradients on every broadcast pattern") {
  Rng rng(9);
  const int R = 4, C = 3;
  const std::vector<std::pair<int, int>> partner = {{R, C}, {1, C}, {R, 1}, {1, 1}};
  for (auto [ar, ac] : partner) {
    for (auto [br, bc] : partner) {
      std::vector<MatrixD> in{random_matrix(rng, ar, ac, 0.5, 2.0), random_matrix(rng, br, bc, 0.5, 2.0)};
      check_gradients("add", in, [](TapeD&, Inputs v) { return v[0] + v[1]; });
      check_gradients("sub", in, [](TapeD&, Inputs v) { return v[0] - v[1]; });
      check_gradients("mul", in, [](TapeD&, Inputs v) { return v[0] * v[1]; });
      check_gradients("div", in, [](TapeD&, Inputs v) { return v[0] / v[1]; });
    }
  }
  // Outer broadcast: column vector against row vector.
  check_gradients("outer mul", {random_matrix(rng, R, 1), random_matrix(rng, 1, C)},
                  [](TapeD&, Inputs v) { return v[0] * v[1]; });
}

TEST_CASE("broadcasting binary ops: values and shape errors") {
  TapeD tape;
  MatrixD a(2, 3), row(1, 3), col(2, 1);
  a << 1, 2, 3, 4, 5, 6;
  row << 10, 20, 30;
  col << 100, 200;
  const MatrixD s = tape.value(tape.constant(a) + tape.constant(row));
  CHECK(s(1, 2) == 36);
  const MatrixD m = tape.value(tape.constant(a) * tape.constant(col));
  CHECK(m(1, 0) == 800);
  CHECK_THROWS_AS(tape.constant(a) + tape.constant(MatrixD::Ones(3, 3)), std::invalid_argument);
}

TEST_CASE("matmul, add_bias, linear, linear_elu, transpose: gradients") {
  Rng rng(10);
  for (auto [m, k, n] : std::vector<std::tuple<int, int, int>>{{1, 1, 1}, {1, 4, 3}, {5, 1, 2}, {4, 3, 1}, {3, 5, 4}}) {
    check_gradients("matmul", {random_matrix(rng, m, k), random_matrix(rng, k, n)},
                    [](TapeD&, Inputs v) { return matmul(v[0], v[1]); });
    check_gradients("add_bias", {random_matrix(rng, m, n), random_matrix(rng, 1, n)},
                    [](TapeD&, Inputs v) { return add_bias(v[0], v[1]); });
    check_gradients("linear", {random_matrix(rng, m, k), random_matrix(rng, k, n), random_matrix(rng, 1, n)},
                    [](TapeD&, Inputs v) { return linear(v[0], v[1], v[2]); });
    check_gradients("linear_elu", {random_matrix(rng, m, k), random_matrix(rng, k, n), random_matrix(rng, 1, n)},
                    [](TapeD&, Inputs v) { return linear_elu(v[0], v[1], v[2]); });
    // A bias matrix (one bias row per input row).
    check_gradients("linear, bias matrix", {random_matrix(rng, m, k), random_matrix(rng, k, n), random_matrix(rng, m, n)},
                    [](TapeD&, Inputs v) { return linear(v[0], v[1], v[2]); });
    check_gradients("linear_elu, bias matrix",
                    {random_matrix(rng, m, k), random_matrix(rng, k, n), random_matrix(rng, m, n)},
                    [](TapeD&, Inputs v) { return linear_elu(v[0], v[1], v[2]); });
    check_gradients("transpose", {random_matrix(rng, m, n)}, [](TapeD&, Inputs v) { return transpose(v[0]); });
    // The fused layer is the product plus the bias, to rounding.
    const MatrixD x = random_matrix(rng, m, k), w = random_matrix(rng, k, n), b = random_matrix(rng, 1, n);
    TapeD t;
    const MatrixD fused = t.value(linear(t.constant(x), t.constant(w), t.constant(b)));
    CHECK((fused - ((x * w).rowwise() + b.row(0))).cwiseAbs().maxCoeff() < 1e-12);
    const MatrixD fused_elu = t.value(linear_elu(t.constant(x), t.constant(w), t.constant(b)));
    CHECK((fused_elu - t.value(elu(t.constant(fused)))).cwiseAbs().maxCoeff() < 1e-12);
    const MatrixD bm = random_matrix(rng, m, n);
    CHECK((t.value(linear(t.constant(x), t.constant(w), t.constant(bm))) - (x * w + bm)).cwiseAbs().maxCoeff() < 1e-12);
  }
  TapeD tape;
  CHECK_THROWS_AS(matmul(tape.constant(MatrixD::Ones(2, 3)), tape.constant(MatrixD::Ones(2, 3))), std::invalid_argument);
  CHECK_THROWS_AS(linear(tape.constant(MatrixD::Ones(2, 3)), tape.constant(MatrixD::Ones(2, 3)), tape.constant(MatrixD::Ones(1, 3))),
                  std::invalid_argument);
  CHECK_THROWS_AS(linear(tape.constant(MatrixD::Ones(2, 3)), tape.constant(MatrixD::Ones(3, 2)), tape.constant(MatrixD::Ones(1, 3))),
                  std::invalid_argument);
  CHECK_THROWS_AS(linear_elu(tape.constant(MatrixD::Ones(2, 3)), tape.constant(MatrixD::Ones(3, 2)), tape.constant(MatrixD::Ones(1, 3))),
                  std::invalid_argument);
  CHECK_THROWS_AS(add_bias(tape.constant(MatrixD::Ones(2, 3)), tape.constant(MatrixD::Ones(2, 3))), std::invalid_argument);
  // A bias with neither one row nor one row per input row.
  CHECK_THROWS_AS(linear(tape.constant(MatrixD::Ones(4, 3)), tape.constant(MatrixD::Ones(3, 2)), tape.constant(MatrixD::Ones(2, 2))),
                  std::invalid_argument);
}

TEST_CASE("reductions: gradients and values") {
  Rng rng(11);
  for (auto [r, c] : test_shapes()) {
    const MatrixD x = random_matrix(rng, r, c);
    check_gradients("sum", {x}, [](TapeD&, Inputs v) { return sum(v[0]); });
    check_gradients("mean", {x}, [](TapeD&, Inputs v) { return mean(v[0]); });
    for (Axis axis : {Axis::Rows, Axis::Cols}) {
      check_gradients("sum axis", {x}, [axis](TapeD&, Inputs v) { return sum(v[0], axis); });
      check_gradients("mean axis", {x}, [axis](TapeD&, Inputs v) { return mean(v[0], axis); });
    }
  }
  TapeD tape;
  MatrixD a(2, 3);
  a << 1, 2, 3, 4, 5, 6;
  const VarD v = tape.constant(a);
  CHECK(tape.value(sum(v, Axis::Rows)) == (MatrixD(1, 3) << 5, 7, 9).finished());
  CHECK(tape.value(mean(v, Axis::Cols)) == (MatrixD(2, 1) << 2, 5).finished());
  CHECK(tape.value(mean(v))(0, 0) == doctest::Approx(3.5));
}

TEST_CASE("softmax family: gradients along both axes") {
  Rng rng(12);
  for (auto [r, c] : test_shapes()) {
    const MatrixD x = random_matrix(rng, r, c, -3, 3);
    for (Axis axis : {Axis::Rows, Axis::Cols}) {
      check_gradients("logsumexp", {x}, [axis](TapeD&, Inputs v) { return logsumexp(v[0], axis); });
      check_gradients("log_softmax", {x}, [axis](TapeD&, Inputs v) { return log_softmax(v[0], axis); });
      check_gradients("softmax", {x}, [axis](TapeD&, Inputs v) { return softmax(v[0], axis); });
    }
  }
}

TEST_CASE("softmax family: values, large logits and -inf lines") {
  const double inf = std::numeric_limits<double>::infinity();
  TapeD tape;
  MatrixD x(3, 3);
  x << 1000, 1001, 1002, -inf, 0, 0, -inf, -inf, -inf;
  const VarD v = tape.constant(x);
  const MatrixD lse = tape.value(logsumexp(v, Axis::Cols));
  CHECK(lse(0, 0) == doctest::Approx(1002 + std::log(1 + std::exp(-1.0) + std::exp(-2.0))));
  CHECK(lse(1, 0) == doctest::Approx(std::log(2.0)));
  CHECK(lse(2, 0) == -inf);
  const MatrixD sm = tape.value(softmax(v, Axis::Cols));
  CHECK(sm.row(0).sum() == doctest::Approx(1.0));
  CHECK(sm(1, 0) == 0.0);
  CHECK(sm.row(2).isZero());
  const MatrixD ls = tape.value(log_softmax(v, Axis::Cols));
  CHECK(ls(1, 1) == doctest::Approx(-std::log(2.0)));
  CHECK(ls(2, 1) == -inf);
  // Along rows: each column normalised.
  const MatrixD smr = tape.value(softmax(tape.constant(MatrixD::Zero(4, 2)), Axis::Rows));
  CHECK(smr(3, 1) == doctest::Approx(0.25));
}

TEST_CASE("layer_norm: gradients and normalisation") {
  Rng rng(13);
  for (auto [r, c] : std::vector<std::pair<int, int>>{{1, 2}, {1, 5}, {4, 2}, {3, 6}}) {
    check_gradients("layer_norm", {random_matrix(rng, r, c, -2, 2), random_matrix(rng, 1, c), random_matrix(rng, 1, c)},
                    [](TapeD&, Inputs v) { return layer_norm(v[0], v[1], v[2]); }, {.rtol = 1e-4, .atol = 1e-6});
    check_gradients("layer_norm_tanh",
                    {random_matrix(rng, r, c, -2, 2), random_matrix(rng, 1, c), random_matrix(rng, 1, c)},
                    [](TapeD&, Inputs v) { return layer_norm_tanh(v[0], v[1], v[2]); }, {.rtol = 1e-4, .atol = 1e-6});
  }
  TapeD tape;
  const MatrixD x = random_matrix(rng, 5, 8, -3, 3);
  const MatrixD y = tape.value(layer_norm(tape.constant(x), tape.constant(MatrixD::Ones(1, 8)),
                                          tape.constant(MatrixD::Zero(1, 8)), 0.0));
  for (int i = 0; i < 5; ++i) {
    CHECK(y.row(i).mean() == doctest::Approx(0.0).epsilon(1e-9));
    CHECK(y.row(i).squaredNorm() / 8 == doctest::Approx(1.0));
  }
  // The no-grad path (no xhat kept) gives the values of the recording one.
  ParameterD gain{"gain", random_matrix(rng, 1, 8), MatrixD::Zero(1, 8)};
  const MatrixD bias = random_matrix(rng, 1, 8);
  TapeD no_grad;
  no_grad.set_requires_grad(false);
  const VarD recorded_var = layer_norm(tape.constant(x), tape.param(gain), tape.constant(bias));
  REQUIRE(tape.requires_grad(recorded_var));
  const MatrixD recorded = tape.value(recorded_var);
  const MatrixD plain = no_grad.value(layer_norm(no_grad.constant(x), no_grad.param(gain), no_grad.constant(bias)));
  CHECK((recorded - plain).cwiseAbs().maxCoeff() < 1e-12);
  // The fused tanh form is tanh of the plain one, recording or not.
  const MatrixD fused = tape.value(layer_norm_tanh(tape.constant(x), tape.param(gain), tape.constant(bias)));
  const MatrixD fused_plain =
      no_grad.value(layer_norm_tanh(no_grad.constant(x), no_grad.param(gain), no_grad.constant(bias)));
  CHECK((fused - recorded.array().tanh().matrix()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((fused_plain - recorded.array().tanh().matrix()).cwiseAbs().maxCoeff() < 1e-12);
}

// Single precision (the AVX-512 row kernels where built) against double, on widths
// below, at and above the 16-lane vector and its 64-wide unrolling, recording (xhat
// kept) and not: values, and the gradients that use the kept statistics.
TEST_CASE("float layer_norm and layer_norm_tanh agree with double") {
  Rng rng(15);
  for (int cols : {5, 16, 64, 100, 256, 263}) {
    CAPTURE(cols);
    const MatrixD x = random_matrix(rng, 7, cols, -3, 3), gain = random_matrix(rng, 1, cols),
                  bias = random_matrix(rng, 1, cols), g = random_matrix(rng, 7, cols);
    for (bool then_tanh : {false, true}) {
      for (bool recording : {false, true}) {
        CAPTURE(then_tanh);
        CAPTURE(recording);
        Parameter px{"x", x.cast<float>(), Matrix::Zero(7, cols)}, pg{"g", gain.cast<float>(), Matrix::Zero(1, cols)};
        ParameterD dx{"x", x, MatrixD::Zero(7, cols)}, dg{"g", gain, MatrixD::Zero(1, cols)};
        Tape tape;
        TapeD tape_d;
        tape.set_requires_grad(recording);
        const auto norm = [&](auto& t, auto xv, auto gv, auto bv) {
          return then_tanh ? layer_norm_tanh(xv, gv, bv) : layer_norm(xv, gv, bv);
        };
        const Var y = norm(tape, tape.param(px), tape.param(pg), tape.constant(Matrix(bias.cast<float>())));
        const VarD y_d = norm(tape_d, tape_d.param(dx), tape_d.param(dg), tape_d.constant(bias));
        CHECK((tape.value(y).cast<double>() - tape_d.value(y_d)).cwiseAbs().maxCoeff() <= 2e-5);
        if (!recording) continue;
        tape.backward(sum(y * tape.constant(Matrix(g.cast<float>()))));
        tape_d.backward(sum(y_d * tape_d.constant(g)));
        CHECK((px.grad.cast<double>() - dx.grad).cwiseAbs().maxCoeff() <= 1e-4);
        CHECK((pg.grad.cast<double>() - dg.grad).cwiseAbs().maxCoeff() <= 1e-4);
      }
    }
  }
}

TEST_CASE("layout ops: gradients") {
  Rng rng(14);
  const MatrixD a = random_matrix(rng, 3, 2), b = random_matrix(rng, 3, 1), c = random_matrix(rng, 1, 2);
  check_gradients("concat_cols", {a, b, a}, [](TapeD&, Inputs v) { return concat_cols({v[0], v[1], v[2]}); });
  check_gradients("concat_rows", {a, c}, [](TapeD&, Inputs v) { return concat_rows({v[0], v[1]}); });
  const MatrixD x = random_matrix(rng, 6, 4);
  check_gradients("slice_cols", {x}, [](TapeD&, Inputs v) { return slice_cols(v[0], 1, 2); });
  check_gradients("slice_cols 1", {x}, [](TapeD&, Inputs v) { return slice_cols(v[0], 3, 1); });
  check_gradients("slice_rows", {x}, [](TapeD&, Inputs v) { return slice_rows(v[0], 2, 3); });
  check_gradients("reshape", {x}, [](TapeD&, Inputs v) { return reshape(v[0], 3, 8); });
  const std::vector<int> rows{2, 0, 2, 5};
  check_gradients("gather_rows", {x}, [&](TapeD&, Inputs v) { return gather_rows(v[0], rows); });
  const std::vector<int> entries{3, 0, 1, 1, 2, 3};
  check_gradients("gather_entries", {x}, [&](TapeD&, Inputs v) { return gather_entries(v[0], entries); });
  check_gradients("time_step + stack_time", {x}, [](TapeD&, Inputs v) {
    // Reverse the 3 time steps of batch 2 and square one of them.
    return stack_time<double>({time_step(v[0], 2, 2), square(time_step(v[0], 1, 2)), time_step(v[0], 0, 2)});
  });
}

TEST_CASE("layout ops: values") {
  TapeD tape;
  MatrixD x(6, 2);  // T = 3, B = 2, K = 2: row = t * B + b
  x << 0, 1, 10, 11, 100, 101, 110, 111, 200, 201, 210, 211;
  const VarD v = tape.constant(x);
  const MatrixD step1 = tape.value(time_step(v, 1, 2));
  CHECK(step1 == (MatrixD(2, 2) << 100, 101, 110, 111).finished());
  const MatrixD back = tape.value(stack_time<double>({time_step(v, 0, 2), time_step(v, 1, 2), time_step(v, 2, 2)}));
  CHECK(back == x);
  const MatrixD r = tape.value(reshape(v, 3, 4));  // T x (B*K)
  CHECK(r.row(1) == (MatrixD(1, 4) << 100, 101, 110, 111).finished());
  const std::vector<int> pick{1, 0, 0, 1, 1, 0};
  CHECK(tape.value(gather_entries(v, pick))(3, 0) == 111);
  CHECK_THROWS_AS(time_step(v, 0, 4), std::invalid_argument);
  CHECK_THROWS_AS(slice_cols(v, 1, 2), std::invalid_argument);
  const std::vector<int> bad{7};
  CHECK_THROWS_AS(gather_rows(v, bad), std::invalid_argument);
  CHECK(!tape.requires_grad(stop_gradient(v)));
  const std::vector<int> labels{2, 0, 2};
  const MatrixD oh = tape.value(one_hot(tape, std::span<const int>(labels), 3));
  CHECK(oh == (MatrixD(3, 3) << 0, 0, 1, 1, 0, 0, 0, 0, 1).finished());
  CHECK_THROWS_AS(one_hot(tape, std::span<const int>(labels), 2), std::invalid_argument);
}

TEST_CASE("stop_gradient: d/dx sum(x * sg(x)) = x") {
  Rng rng(18);
  ParameterD p{"x", random_matrix(rng, 3, 2), {}};
  TapeD tape;
  const VarD x = tape.param(p);
  tape.backward(sum(x * stop_gradient(x)));
  CHECK((p.grad - p.value).norm() < 1e-12);
}

TEST_CASE("multi_head_linear: gradients and per-row head selection") {
  Rng rng(15);
  const int heads = 3, in = 4, out = 2;
  const std::vector<int> head{2, 0, 2, 2, 1};  // head 1 once, head 0 once, head 2 thrice
  check_gradients("multi_head_linear",
                  {random_matrix(rng, 5, in), random_matrix(rng, heads * in, out), random_matrix(rng, heads, out)},
                  [&](TapeD&, Inputs v) { return multi_head_linear(v[0], v[1], v[2], head); });
  const std::vector<int> one_head{1, 1};  // unused heads get no gradient and must not break
  check_gradients("multi_head_linear one head",
                  {random_matrix(rng, 2, in), random_matrix(rng, heads * in, out), random_matrix(rng, heads, out)},
                  [&](TapeD&, Inputs v) { return multi_head_linear(v[0], v[1], v[2], one_head); });
  const std::vector<int> in_blocks{0, 0, 1, 2, 2};  // rows already grouped: the in-place path
  check_gradients("multi_head_linear grouped rows",
                  {random_matrix(rng, 5, in), random_matrix(rng, heads * in, out), random_matrix(rng, heads, out)},
                  [&](TapeD&, Inputs v) { return multi_head_linear(v[0], v[1], v[2], in_blocks); });
  TapeD tape;
  const MatrixD x = random_matrix(rng, 5, in), w = random_matrix(rng, heads * in, out), b = random_matrix(rng, heads, out);
  const MatrixD y = tape.value(multi_head_linear(tape.constant(x), tape.constant(w), tape.constant(b), head));
  for (int r = 0; r < 5; ++r) {
    const int h = head[static_cast<std::size_t>(r)];
    const MatrixD expect = x.row(r) * w.middleRows(h * in, in) + b.row(h);
    CHECK((y.row(r) - expect).norm() < 1e-12);
  }
  const MatrixD yg = tape.value(multi_head_linear(tape.constant(x), tape.constant(w), tape.constant(b), in_blocks));
  for (int r = 0; r < 5; ++r) {
    const int h = in_blocks[static_cast<std::size_t>(r)];
    CHECK((yg.row(r) - (x.row(r) * w.middleRows(h * in, in) + b.row(h))).norm() < 1e-12);
  }
}

TEST_CASE("tape: reuse without reallocation, no-grad mode, accumulation") {
  Rng rng(16);
  ParameterD w{"w", random_matrix(rng, 3, 2), {}};
  TapeD tape;
  const MatrixD x = random_matrix(rng, 4, 3);
  const double* buffer = nullptr;
  for (int step = 0; step < 3; ++step) {
    tape.clear();
    const VarD h = tanh(matmul(tape.constant(x), tape.param(w)));
    if (step == 0) buffer = tape.value(h).data();
    CHECK(tape.value(h).data() == buffer);  // same node buffer reused
    tape.backward(sum(h));
  }
  // Three backward passes accumulate three identical gradients.
  TapeD fresh;
  ParameterD w1{"w", w.value, {}};
  fresh.backward(sum(tanh(matmul(fresh.constant(x), fresh.param(w1)))));
  CHECK((w.grad - 3.0 * w1.grad).norm() < 1e-12);

  tape.clear();
  tape.set_requires_grad(false);
  const VarD y = tanh(matmul(tape.constant(x), tape.param(w)));
  CHECK(!tape.requires_grad(y));
  CHECK_THROWS_AS(tape.backward(sum(y)), std::logic_error);
  tape.set_requires_grad(true);
  tape.clear();
  CHECK_THROWS_AS(tape.backward(tape.constant(x)), std::invalid_argument);  // not 1 x 1

  // constant_ref reads the matrix in place (no copy) and takes no gradient, while the
  // parameter beside it does.
  tape.clear();
  const VarD ref = tape.constant_ref(x);
  CHECK(tape.value(ref).data() == x.data());
  CHECK(!tape.requires_grad(ref));
  ParameterD w2{"w", w.value, {}};
  tape.backward(sum(tanh(matmul(ref, tape.param(w2)))));
  CHECK((w2.grad - w1.grad).norm() < 1e-12);
  CHECK_THROWS(tape.grad(ref));
}

// Intermediate gradients are written by their first rule instead of zeroed and added
// to (Tape::grad_buffer(id, first)): a node read by several consumers (a product, an
// elementwise op and a layer norm, each of them the first writer once) still sums every
// contribution (finite differences), the float kernels agree with double, a node no
// gradient reaches reads as zero and sends nothing on, and a second backward over the
// same tape starts from empty accumulators again.
template <class V, class P>
std::pair<V, V> shared_consumers(V x, V w, V v, V gain, V bias, P half, int order) {
  const V h = linear_elu(x, w, bias);
  const V dead = tanh(matmul(h, v));  // never reaches the loss
  // The consumers are recorded in a rotated order, so each kind runs first in backward.
  std::array<V, 3> parts;
  for (int k = 0; k < 3; ++k) {
    const int which = (order + k) % 3;
    parts[std::size_t(which)] = which == 0   ? sum(matmul(h, v))
                                : which == 1 ? sum(tanh(h))
                                             : sum(layer_norm(h, gain, bias) * half);
  }
  return {parts[0] + parts[1] + parts[2], dead};
}

TEST_CASE("tape: gradients written once are complete, dead branches read zero") {
  Rng rng(18);
  const MatrixD x = random_matrix(rng, 40, 24), w = random_matrix(rng, 24, 24), v = random_matrix(rng, 24, 3);
  const MatrixD gain = random_matrix(rng, 1, 24), bias = random_matrix(rng, 1, 24);
  for (int order = 0; order < 3; ++order) {
    CAPTURE(order);
    check_gradients("shared consumers", {x, w, v, gain, bias}, [&](TapeD&, std::span<const VarD> in) {
      return shared_consumers(in[0], in[1], in[2], in[3], in[4], 0.5, order).first;
    });
    Parameter fw{"w", w.cast<float>(), {}}, fv{"v", v.cast<float>(), {}}, fg{"g", gain.cast<float>(), {}},
        fb{"b", bias.cast<float>(), {}};
    ParameterD dw{"w", w, {}}, dv{"v", v, {}}, dg{"g", gain, {}}, db{"b", bias, {}};
    Tape tape;
    TapeD tape_d;
    const auto [loss, dead] = shared_consumers(tape.constant(x.cast<float>()), tape.param(fw), tape.param(fv),
                                               tape.param(fg), tape.param(fb), 0.5f, order);
    const auto [loss_d, dead_d] =
        shared_consumers(tape_d.constant(x), tape_d.param(dw), tape_d.param(dv), tape_d.param(dg), tape_d.param(db), 0.5,
                         order);
    tape.backward(loss);
    tape_d.backward(loss_d);
    CHECK(tape.grad(dead).isZero());
    CHECK((fw.grad.cast<double>() - dw.grad).cwiseAbs().maxCoeff() < 1e-3);
    CHECK((fv.grad.cast<double>() - dv.grad).cwiseAbs().maxCoeff() < 1e-3);
    // Again on the same tape: parameters accumulate a second copy, intermediates do not.
    const Matrix w_grad = fw.grad;
    tape.backward(loss);
    CHECK((fw.grad - 2.0f * w_grad).cwiseAbs().maxCoeff() < 1e-4f);
  }
}

TEST_CASE("float instantiation matches double") {
  Rng rng(17);
  const MatrixD xd = random_matrix(rng, 5, 4), wd = random_matrix(rng, 4, 3);
  Tape tf;
  TapeD td;
  Parameter wf{"w", wd.cast<float>(), {}};
  ParameterD wdd{"w", wd, {}};
  tf.backward(sum(log_softmax(elu(matmul(tf.constant(xd.cast<float>()), tf.param(wf))), Axis::Cols) * 2.0f));
  td.backward(sum(log_softmax(elu(matmul(td.constant(xd), td.param(wdd))), Axis::Cols) * 2.0));
  CHECK((wf.grad.cast<double>() - wdd.grad).norm() < 1e-4);
}

}  // namespace
}  // namespace ho2
