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
