// Modules: gradient checks through their parameters and inputs, structure and names.
#include "gradcheck.hpp"

#include "ho2/ad/modules.hpp"

namespace ho2 {
namespace {

// Finite differences on every parameter of a paper-style torso (layer norm + tanh on
// the first layer), at batch 1 and 5.
TEST_CASE("modules: parameter gradients of an Mlp") {
  Rng rng(21);
  for (int rows : {1, 5}) {
    ParameterSetD params;
    MlpD mlp(params, "mlp", 3, {4, 4, 2}, rng, {.layer_norm_tanh_first = true});
    const MatrixD x = random_matrix(rng, rows, 3);
    // Gradient w.r.t. every parameter, by finite differences on the set itself.
    TapeD tape;
    params.zero_grad();
    const VarD xv = tape.constant(x);
    tape.backward(sum(square(mlp(xv))));
    for (ParameterD& p : params) {
      for (Eigen::Index i = 0; i < p.value.size(); ++i) {
        const double saved = p.value.data()[i];
        auto f = [&](double v) {
          p.value.data()[i] = v;
          TapeD t;
          t.set_requires_grad(false);
          const double out = t.value(sum(square(mlp(t.constant(x)))))(0, 0);
          p.value.data()[i] = saved;
          return out;
        };
        const double numeric = (f(saved + 1e-6) - f(saved - 1e-6)) / 2e-6;
        INFO(p.name << "[" << i << "] analytic " << p.grad.data()[i] << " numeric " << numeric);
        CHECK(std::abs(p.grad.data()[i] - numeric) <= 1e-6 + 1e-5 * std::abs(numeric));
      }
    }
  }
}

// The split evaluation (a shared leading part of the input, the rest per row) is the
// network on the whole input: values to rounding, and the same parameter gradients,
// for the paper's torso (layer norm first layer) and a plain elu network; one shared
// row per three evaluated rows, as the E-step's samples share a state.
TEST_CASE("modules: Mlp leading / with_leading equals the network on the concatenated input") {
  Rng rng(24);
  for (bool norm : {true, false}) {
    CAPTURE(norm);
    ParameterSetD params;
    MlpD mlp(params, "mlp", 5, {6, 4, 2}, rng, {.layer_norm_tanh_first = norm});
    const MatrixD u = random_matrix(rng, 2, 3), v = random_matrix(rng, 6, 2), g = random_matrix(rng, 6, 2);
    const std::vector<int> state{0, 1, 0, 1, 0, 1};
    MatrixD whole(6, 5);
    for (int r = 0; r < 6; ++r) whole.row(r) << u.row(state[r]), v.row(r);
    TapeD tape;
    params.zero_grad();
    const VarD full = mlp(tape.constant(whole));
    tape.backward(sum(full * tape.constant(g)));
    std::vector<MatrixD> full_grads;
    for (const ParameterD& p : params) full_grads.push_back(p.grad);
    TapeD split_tape;
    params.zero_grad();
    const VarD share = gather_rows(mlp.leading(split_tape.constant(u)), state);
    const VarD split = mlp.with_leading(split_tape.constant(v), share);
    CHECK((split_tape.value(split) - tape.value(full)).cwiseAbs().maxCoeff() < 1e-12);
    split_tape.backward(sum(split * split_tape.constant(g)));
    std::size_t i = 0;
    for (const ParameterD& p : params) {
      INFO(p.name);
      CHECK((p.grad - full_grads[i++]).cwiseAbs().maxCoeff() < 1e-12);
    }
    check_gradients("Mlp with_leading", {u, v},
                    [&](TapeD&, std::span<const VarD> x) { return mlp.with_leading(x[1], gather_rows(mlp.leading(x[0]), state)); },
                    {.rtol = 1e-4, .atol = 1e-6});
    CHECK_THROWS_AS(mlp.leading(tape.constant(random_matrix(rng, 2, 6))), std::invalid_argument);
  }
}

// with_leading followed by a one-column multi-head layer: the torso's last elu layer
// and the head as one linear_elu_head node give the network's values (no gradients)
// and its parameter gradients (recording).
TEST_CASE("modules: Mlp with_leading and a scalar head equals the head on with_leading") {
  Rng rng(25);
  ParameterSetD params;
  MlpD mlp(params, "mlp", 5, {6, 4}, rng, {.layer_norm_tanh_first = true, .activate_final = true});
  MultiHeadLinearD head(params, "head", 4, 1, 2, rng);
  const MatrixD u = random_matrix(rng, 2, 3), v = random_matrix(rng, 6, 2);
  const std::vector<int> state{0, 1, 0, 1, 0, 1}, task{1, 0, 0, 1, 1, 0};
  for (bool record : {false, true}) {
    CAPTURE(record);
    TapeD tape, fused_tape;
    tape.set_requires_grad(record);
    fused_tape.set_requires_grad(record);
    params.zero_grad();
    const VarD plain = head(mlp.with_leading(tape.constant(v), gather_rows(mlp.leading(tape.constant(u)), state)), task);
    if (record) tape.backward(sum(plain));
    std::vector<MatrixD> plain_grads;
    for (const ParameterD& p : params) plain_grads.push_back(p.grad);
    params.zero_grad();
    const VarD fused = mlp.with_leading(fused_tape.constant(v), gather_rows(mlp.leading(fused_tape.constant(u)), state),
                                        head, task);
    CHECK((fused_tape.value(fused) - tape.value(plain)).cwiseAbs().maxCoeff() < 1e-12);
    if (!record) continue;
    fused_tape.backward(sum(fused));
    std::size_t i = 0;
    for (const ParameterD& p : params) {
      INFO(p.name);
      CHECK((p.grad - plain_grads[i++]).cwiseAbs().maxCoeff() < 1e-12);
    }
  }
}

TEST_CASE("modules: input gradients (Linear, LayerNorm, Mlp, MultiHeadLinear)") {
  Rng rng(22);
  ParameterSetD params;
  LinearD lin(params, "lin", 3, 2, rng);
  LayerNormD ln(params, "ln", 3);
  MlpD mlp(params, "mlp", 3, {5, 2}, rng);
  MlpD mlp_final(params, "mlpf", 3, {4}, rng, {.activation = Activation::Tanh, .activate_final = true});
  MultiHeadLinearD heads(params, "heads", 3, 2, 3, rng);
  const std::vector<int> task{2, 0, 0, 1};
  for (int rows : {1, 4}) {
    const MatrixD x = random_matrix(rng, rows, 3);
    std::vector<int> t(task.begin(), task.begin() + rows);
    check_gradients("Linear", {x}, [&](TapeD&, std::span<const VarD> v) { return lin(v[0]); });
    check_gradients("LayerNorm", {x}, [&](TapeD&, std::span<const VarD> v) { return ln(v[0]); }, {.rtol = 1e-4, .atol = 1e-6});
    check_gradients("Mlp", {x}, [&](TapeD&, std::span<const VarD> v) { return mlp(v[0]); });
    check_gradients("Mlp activate_final", {x}, [&](TapeD&, std::span<const VarD> v) { return mlp_final(v[0]); });
    check_gradients("MultiHeadLinear", {x}, [&](TapeD&, std::span<const VarD> v) { return heads(v[0], t); });
  }
}

TEST_CASE("modules: parameter names, counts and the paper's torso structure") {
  Rng rng(23);
  ParameterSet params;
  Mlp torso(params, "policy", 64, {256, 256, 16}, rng, {.layer_norm_tanh_first = true});
  CHECK(params.size() == 8);  // 3 x (weight, bias) + norm gain, bias
  CHECK(params.count() == 64 * 256 + 256 + 256 * 256 + 256 + 256 * 16 + 16 + 2 * 256);
  CHECK(params.get("policy.0.weight").value.rows() == 64);
  CHECK(params.get("policy.norm.gain").value.isOnes());
  CHECK(params.find("nope") == nullptr);
  CHECK_THROWS_AS(params.get("nope"), std::out_of_range);
  CHECK_THROWS_AS(params.add("policy.0.weight", 1, 1), std::invalid_argument);
  // First-layer output is layer-normed then tanh'ed: values in (-1, 1) right after it.
  Tape tape;
  const Var x = tape.constant(Matrix::Random(7, 64) * 10.0f);
  CHECK(torso(x).cols() == 16);
  const float bound = 1.0f / std::sqrt(64.0f);
  CHECK(params.get("policy.0.weight").value.cwiseAbs().maxCoeff() <= bound);
  MultiHeadLinear heads(params, "q", 16, 1, 4, rng);
  CHECK(heads.heads() == 4);
  CHECK(params.get("q.weight").value.rows() == 64);
}

TEST_CASE("ParameterSet: copy_from for target networks, zero_grad, iteration") {
  Rng rng(24);
  ParameterSet online, target;
  Mlp a(online, "q", 4, {8, 1}, rng);
  Mlp b(target, "q", 4, {8, 1}, rng);
  CHECK(online.get("q.0.weight").value != target.get("q.0.weight").value);
  target.copy_from(online);
  for (std::size_t i = 0; i < online.size(); ++i) CHECK(online[i].value == target[i].value);
  ParameterSet other;
  Mlp c(other, "q", 4, {9, 1}, rng);
  CHECK_THROWS_AS(target.copy_from(other), std::invalid_argument);
  for (Parameter& p : online) p.grad.setOnes();
  online.zero_grad();
  int n = 0;
  for (const Parameter& p : online) {
    CHECK(p.grad.isZero());
    ++n;
  }
  CHECK(n == 4);
}

}  // namespace
}  // namespace ho2
