#pragma once
// The one finite-difference gradient checker every op and module test uses.
// Each input becomes a double-precision parameter; the checked scalar is
// sum(W .* f(inputs)) with a fixed random W, so a wrong (e.g. transposed or
// misrouted) gradient cannot cancel out. Central differences on every input entry
// are compared with the tape gradient under |a - n| <= atol + rtol * max(|a|, |n|).
#include <doctest/doctest.h>

#include "ho2/ad/ops.hpp"
#include "ho2/rng.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace ho2 {

using GradFn = std::function<VarD(TapeD&, std::span<const VarD>)>;

// Matrix of uniform entries in [lo, hi).
inline MatrixD random_matrix(Rng& rng, int rows, int cols, double lo = -1.0, double hi = 1.0) {
  MatrixD m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = lo + (hi - lo) * rng.uniform();
  return m;
}

struct GradCheckOptions {
  double eps = 1e-6;
  double rtol = 1e-5;
  double atol = 1e-7;
};

// Checks the tape gradient of f with respect to every entry of every input.
inline void check_gradients(const std::string& what, std::vector<MatrixD> inputs, const GradFn& f,
                            GradCheckOptions opt = {}) {
  std::vector<ParameterD> params(inputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    params[k].name = "in" + std::to_string(k);
    params[k].value = std::move(inputs[k]);
  }
  TapeD tape;
  MatrixD weights;
  auto loss = [&](bool record) {
    tape.clear();
    std::vector<VarD> vars;
    for (auto& p : params) vars.push_back(tape.param(p));
    VarD out = f(tape, vars);
    if (weights.size() == 0) {
      Rng rng(1234);
      weights = random_matrix(rng, out.rows(), out.cols(), 0.5, 1.5);
    }
    VarD l = sum(out * tape.constant(weights));
    if (record) tape.backward(l);
    return tape.value(l)(0, 0);
  };
  for (auto& p : params) p.grad.setZero(p.value.rows(), p.value.cols());
  loss(true);
  for (std::size_t k = 0; k < params.size(); ++k) {
    ParameterD& p = params[k];
    const MatrixD analytic = p.grad;
    for (Eigen::Index i = 0; i < p.value.size(); ++i) {
      const double saved = p.value.data()[i];
      p.value.data()[i] = saved + opt.eps;
      const double up = loss(false);
      p.value.data()[i] = saved - opt.eps;
      const double down = loss(false);
      p.value.data()[i] = saved;
      const double numeric = (up - down) / (2.0 * opt.eps);
      const double a = analytic.data()[i];
      const double tol = opt.atol + opt.rtol * std::max(std::abs(a), std::abs(numeric));
      INFO(what << ": input " << k << " (" << p.value.rows() << "x" << p.value.cols() << ") entry " << i
                << " analytic " << a << " numeric " << numeric);
      CHECK(std::abs(a - numeric) <= tol);
    }
  }
}

// Shapes every op is checked on: single entries, single rows, single columns, general.
inline std::vector<std::pair<int, int>> test_shapes() { return {{1, 1}, {1, 5}, {4, 1}, {3, 4}, {6, 3}}; }

}  // namespace ho2
