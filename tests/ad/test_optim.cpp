// Adam against hand-computed steps, gradient clipping, save/load round trips and the
// typed rejection of damaged or mismatched archives.
#include <doctest/doctest.h>

#include "ho2/ad/adam.hpp"
#include "ho2/ad/grad_clip.hpp"
#include "ho2/ad/modules.hpp"
#include "ho2/ad/serialization.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace ho2 {
namespace {

TEST_CASE("Adam: first steps against hand-computed values") {
  ParameterSetD params;
  ParameterD& p = params.add("p", 1, 2);
  p.value << 1.0, -2.0;
  AdamD adam(params, {.learning_rate = 0.1, .beta1 = 0.9, .beta2 = 0.999, .epsilon = 1e-8});
  // Step 1 with g = (0.5, -4): m_hat = g, v_hat = g^2, so each entry moves by lr * sign(g).
  p.grad << 0.5, -4.0;
  adam.step();
  CHECK(p.value(0, 0) == doctest::Approx(1.0 - 0.1 * 0.5 / (0.5 + 1e-8)));
  CHECK(p.value(0, 1) == doctest::Approx(-2.0 + 0.1 * 4.0 / (4.0 + 1e-8)));
  // Step 2 with g = (1, 0): m = 0.9*0.05 + 0.1*1 = 0.145, v = 0.999*0.00025 + 0.001*1.
  p.grad << 1.0, 0.0;
  const double before = p.value(0, 0);
  adam.step();
  const double m = 0.9 * 0.05 + 0.1 * 1.0, v = 0.999 * 0.00025 + 0.001 * 1.0;
  const double m_hat = m / (1 - 0.9 * 0.9), v_hat = v / (1 - 0.999 * 0.999);
  CHECK(p.value(0, 0) == doctest::Approx(before - 0.1 * m_hat / (std::sqrt(v_hat) + 1e-8)).epsilon(1e-12));
  CHECK(adam.step_count() == 2);
}

TEST_CASE("Adam: float and double agree; minimises a quadratic") {
  ParameterSet pf;
  ParameterSetD pd;
  pf.add("x", 1, 3).value << 3.0f, -1.0f, 0.5f;
  pd.add("x", 1, 3).value << 3.0, -1.0, 0.5;
  Adam af(pf, {.learning_rate = 0.05});
  AdamD ad(pd, {.learning_rate = 0.05});
  for (int i = 0; i < 500; ++i) {
    pf[0].grad = 2.0f * pf[0].value;
    pd[0].grad = 2.0 * pd[0].value;
    af.step();
    ad.step();
  }
  CHECK((pf[0].value.cast<double>() - pd[0].value).norm() < 1e-3);
  CHECK(pd[0].value.norm() < 0.05);
}

TEST_CASE("clip_grad_norm: scales to the limit, leaves small gradients alone") {
  ParameterSetD params;
  params.add("a", 1, 2).grad << 3.0, 0.0;
  params.add("b", 1, 1).grad << 4.0;
  CHECK(grad_norm(params) == doctest::Approx(5.0));
  CHECK(clip_grad_norm(params, 10.0) == doctest::Approx(5.0));
  CHECK(params[1].grad(0, 0) == 4.0);
  CHECK(clip_grad_norm(params, 1.0) == doctest::Approx(5.0));
  CHECK(grad_norm(params) == doctest::Approx(1.0));
  CHECK(params[0].grad(0, 0) == doctest::Approx(0.6));
  CHECK_THROWS_AS(clip_grad_norm(params, 0.0), std::invalid_argument);
}

TEST_CASE("grad_norm of float parameters over many blocks matches the double-precision norm") {
  ParameterSet params;
  Rng rng(4);
  const struct {
    const char* name;
    int rows, cols;
  } shapes[] = {{"three_blocks", 3, 1000}, {"one_partial", 1, 700}, {"sixty_four", 256, 256}};
  for (const auto& shape : shapes) {
    Parameter& p = params.add(shape.name, shape.rows, shape.cols);
    for (Eigen::Index i = 0; i < p.grad.size(); ++i) p.grad.data()[i] = float(rng.normal());
  }
  params.add("frozen", 1, 5).grad.setConstant(100.0f);
  params[3].trainable = false;
  double sq = 0.0;
  for (int i = 0; i < 3; ++i) sq += params[i].grad.cast<double>().squaredNorm();
  CHECK(grad_norm(params) == doctest::Approx(std::sqrt(sq)).epsilon(1e-6));
}

// A small network with an Adam state that has taken a few steps.
struct Trained {
  ParameterSet params;
  Rng rng{5};
  Mlp mlp{params, "net", 3, {4, 2}, rng, {.layer_norm_tanh_first = true}};
  Adam adam{params};
  Trained() {
    for (int i = 0; i < 3; ++i) {
      Tape tape;
      tape.backward(sum(square(mlp(tape.constant(Matrix::Ones(2, 3))))));
      adam.step();
      params.zero_grad();
    }
  }
};

TEST_CASE("save/load: parameters and Adam state round trip bit-exactly") {
  Trained a;
  std::stringstream ps, as;
  save_parameters(a.params, ps);
  a.adam.save(as);
  Trained b;
  for (Parameter& p : b.params) p.value.setRandom();
  load_parameters(b.params, ps);
  b.adam.load(as);
  for (std::size_t i = 0; i < a.params.size(); ++i)
    CHECK(std::memcmp(a.params[i].value.data(), b.params[i].value.data(), a.params[i].value.size() * sizeof(float)) == 0);
  CHECK(b.adam.step_count() == a.adam.step_count());
  // Identical future: one more step from identical gradients gives identical values.
  for (Trained* t : {&a, &b}) {
    for (Parameter& p : t->params) p.grad.setConstant(0.25f);
    t->adam.step();
  }
  for (std::size_t i = 0; i < a.params.size(); ++i) CHECK(a.params[i].value == b.params[i].value);
  // Files too.
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "ho2_ad_params_test.bin";
  save_parameters(a.params, file);
  load_parameters(b.params, file);
  CHECK(a.params[0].value == b.params[0].value);
  std::filesystem::remove(file);
  CHECK_THROWS_AS(load_parameters(b.params, file), SerializationError);
}

TEST_CASE("save/load: an Adam state saved before its first step loads and steps as a fresh one") {
  ParameterSet params;
  Rng rng{5};
  Mlp mlp{params, "net", 3, {4, 2}, rng, {}};
  Adam fresh{params};
  std::stringstream state;
  fresh.save(state);  // no step yet: zero moments for every parameter
  Adam loaded{params};
  loaded.load(state);
  CHECK(loaded.step_count() == 0);
  std::vector<Matrix> start, after_fresh;
  for (const Parameter& p : params) start.push_back(p.value);
  for (Parameter& p : params) p.grad.setConstant(0.5f);
  fresh.step();
  for (std::size_t i = 0; i < params.size(); ++i) {
    after_fresh.push_back(params[i].value);
    params[i].value = start[i];
  }
  loaded.step();
  for (std::size_t i = 0; i < params.size(); ++i) CHECK(params[i].value == after_fresh[i]);

  // An archive without moments: at step 0 a fresh state (as checkpoints written before
  // the first learner step held it), after a step a mismatch.
  ParameterSet none;
  Adam empty{none};
  std::stringstream at_zero;
  empty.save(at_zero);
  Adam from_empty{params};
  from_empty.load(at_zero);
  CHECK(from_empty.step_count() == 0);
  empty.step();
  std::stringstream at_one;
  empty.save(at_one);
  CHECK_THROWS_AS(from_empty.load(at_one), SerializationError);
}

TEST_CASE("save/load: damaged and mismatched archives raise SerializationError") {
  Trained a;
  std::stringstream ps;
  save_parameters(a.params, ps);
  const std::string bytes = ps.str();
  Trained b;
  const Matrix untouched = b.params[0].value;

  auto load_bytes = [&](const std::string& data) {
    std::stringstream s(data);
    load_parameters(b.params, s);
  };
  // Every truncation point is rejected and leaves the target unchanged.
  for (std::size_t cut : {std::size_t(0), std::size_t(5), std::size_t(12), std::size_t(40), bytes.size() / 2, bytes.size() - 1}) {
    CHECK_THROWS_AS(load_bytes(bytes.substr(0, cut)), SerializationError);
    CHECK(b.params[0].value == untouched);
  }
  std::string bad_magic = bytes;
  bad_magic[0] = 'X';
  CHECK_THROWS_WITH_AS(load_bytes(bad_magic), doctest::Contains("magic"), SerializationError);
  std::string bad_version = bytes;
  bad_version[8] = 7;  // format version field follows the 8-byte magic
  CHECK_THROWS_WITH_AS(load_bytes(bad_version), doctest::Contains("version"), SerializationError);
  // Wrong shapes: same names, different widths.
  ParameterSet wider;
  Rng rng(1);
  Mlp m(wider, "net", 3, {5, 2}, rng, {.layer_norm_tanh_first = true});
  std::stringstream ws(bytes);
  CHECK_THROWS_WITH_AS(load_parameters(wider, ws), doctest::Contains("expected"), SerializationError);
  // Wrong names, wrong kind, wrong scalar type.
  ParameterSet renamed;
  Mlp r(renamed, "other", 3, {4, 2}, rng, {.layer_norm_tanh_first = true});
  std::stringstream rs(bytes);
  CHECK_THROWS_WITH_AS(load_parameters(renamed, rs), doctest::Contains("'net.0.weight'"), SerializationError);
  std::stringstream as;
  a.adam.save(as);
  CHECK_THROWS_WITH_AS(load_bytes(as.str()), doctest::Contains("'adam'"), SerializationError);
  ParameterSetD doubles;
  doubles.add("x", 1, 1);
  std::stringstream ds(bytes);
  CHECK_THROWS_WITH_AS(load_parameters(doubles, ds), doctest::Contains("scalars"), SerializationError);
  // Adam state for other parameters.
  Adam other_adam(wider);
  std::stringstream as2(as.str());
  CHECK_THROWS_AS(other_adam.load(as2), SerializationError);
}

}  // namespace
}  // namespace ho2
