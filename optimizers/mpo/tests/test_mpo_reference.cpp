// Differential test of the flat MPO learner step (issue #16). MpoOptimizer with the
// real gaussian policy head and the forward inference takes steps on small batches
// (a termination, a truncation and padding rows); before every step the test copies
// every weight the step reads, and after it an independent double-precision
// reference recomputes the step from those weights, the same batch and the E-step
// samples the optimizer drew (MpoOptimizer::sample_actions). They must agree on the
// E-step weights, every loss and KL metric, the raw gradients of the policy and the
// critic (max_grad_norm = 0: the optimizer then only measures the norm, grad_norm,
// and leaves .grad as the backward pass wrote it), the dual gradients and the duals
// after their Adam step.
//
// The reference is written from optimizers/mpo/README.md ("One learner step") and
// the HO2 paper's appendix C, not from the optimizer's helpers: the MPO equations
// (critic targets, temperature dual and its derivative, softmax weights, decoupled
// likelihood, decoupled KLs, their derivatives with respect to the policy's mean and
// stddev, dual gradients, Adam on the duals) are plain double loops. The networks
// are rebuilt from their parameter values with the framework's double tape ops
// (linear, layer_norm, tanh, elu, softplus; each finite-difference checked in the
// framework's tests), unfused, and only back-propagate the reference's own
// closed-form output gradients (a surrogate sum(out * dL/dout)); those closed forms
// are themselves checked against central differences of the reference's loss.
// HO2_REF_VERBOSE=1 in the environment prints every compared scalar.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "ho2/ad/ops.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/threads.hpp"
#include "../mpo_optimizer.hpp"
#include "../mpo_settings.hpp"
#include "../../../plugins/forward/forward_inference.hpp"
#include "../../../policies/gaussian/gaussian_policy.hpp"
#include "../../../policies/gaussian/gaussian_settings.hpp"

namespace {

using ho2::MatrixD;
using ho2::TapeD;
using ho2::VarD;
using Values = std::map<std::string, MatrixD>;

// The problem: observation 5, action 2 (asymmetric bounds, so the squashed mean's
// mid + half * tanh is exercised), one task; T = 3 steps of B = 6 segments; N = 4
// samples per state.
constexpr int kObs = 5, kAct = 2, kT = 3, kB = 6, kN = 4;
constexpr int kR = kT * kB, kR1 = (kT + 1) * kB;
const std::vector<float> kLow = {-1.0f, -0.5f}, kHigh = {1.0f, 1.5f};

// Optimizer settings the reference reads (written out, not taken from the defaults).
constexpr double kGamma = 0.95, kRewardScale = 1.5;
constexpr double kEpsilon = 0.1, kEpsilonMu = 2e-3, kEpsilonSigma = 2e-4;
constexpr double kInitialTemperature = 0.5, kInitialDualMean = 10.0, kInitialDualCov = 100.0;
constexpr double kDualLearningRate = 1e-2;
// Policy settings the reference reads.
constexpr double kInitScale = 0.4, kMinScale = 0.01;
constexpr double kLayerNormEps = 1e-5;  // BasicLayerNorm's default, both networks

// Tolerances: scalars |actual - expected| <= kRtol |expected| + kAtol; a tensor
// (weights, gradients) max |actual - expected| <= kRtol max |expected| (float
// rounding of entries that nearly cancel is relative to the tensor's scale).
// The stddev KL has an absolute floor instead: in float, log(s / s_t) + s_t^2 /
// (2 s^2) - 1/2 cancels to ~1e-8 (measured 7e-9 at KL 1e-4; 1e-9 at online == target),
// and the cov dual's gradient (epsilon_sigma - KL) sigmoid(p) inherits it.
constexpr double kRtol = 1e-4, kAtol = 1e-9, kKlCovAtol = 3e-8;

ho2::EnvSpec flat_env() {
  ho2::EnvSpec env;
  env.groups = {{"proprio", 0, kObs}};
  env.observation_size = kObs;
  env.action_size = kAct;
  env.action_low = kLow;
  env.action_high = kHigh;
  env.task_names = {"main"};
  env.max_episode_steps = 100;
  return env;
}

template <std::size_t M>
ho2::Settings resolve(const ho2::SettingSpec (&table)[M], const char* section, const std::vector<std::string>& set) {
  return ho2::resolve_settings(ho2::make_schema(table, M), section, set);
}

std::vector<std::string> mpo_settings(const std::vector<std::string>& extra) {
  std::vector<std::string> s = {"critic_torso=[16, 16]",
                                "critic_head=[]",
                                "action_samples=4",
                                "gamma=0.95",
                                "reward_scale=1.5",
                                "epsilon=0.1",
                                "epsilon_mu=2e-3",
                                "epsilon_sigma=2e-4",
                                "initial_temperature=0.5",
                                "initial_dual_mean=10.0",
                                "initial_dual_cov=100.0",
                                "dual_learning_rate=1e-2",
                                // Large steps, so that after the first step online and
                                // target differ clearly (KLs, decoupling, critic vs target).
                                "policy_learning_rate=1e-2",
                                "critic_learning_rate=1e-2",
                                "max_grad_norm=0.0",
                                "target_period=1000",
                                "action_penalty=false"};
  s.insert(s.end(), extra.begin(), extra.end());
  return s;
}

// Random segments with a termination, a truncation and padding:
//   segment 1 terminates at t = 1 (d = 0), t = 2 is padding;
//   segment 4 is truncated after t = 1 (d = 1, bootstraps from s_2), t = 2 is padding;
//   segment 2 terminates at its last step t = 2.
ho2::SegmentBatch make_batch(std::uint64_t seed) {
  ho2::Rng rng(seed);
  ho2::SegmentBatch b;
  b.steps = kT;
  b.batch = kB;
  b.observations.resize(kR1, kObs);
  for (Eigen::Index i = 0; i < b.observations.size(); ++i) b.observations.data()[i] = static_cast<float>(rng.normal());
  b.actions.resize(kR, kAct);
  for (int r = 0; r < kR; ++r)
    for (int a = 0; a < kAct; ++a)
      b.actions(r, a) = static_cast<float>(kLow[a] + (kHigh[a] - kLow[a]) * rng.uniform());
  b.rewards.resize(kR, 1);
  for (int r = 0; r < kR; ++r) b.rewards(r, 0) = static_cast<float>(2.0 * rng.uniform() - 0.5);
  b.options.assign(kR, 0);
  b.discounts.assign(kR, 1.0f);
  b.valid.assign(kR, 1.0f);
  b.tasks.assign(kB, 0);
  b.discounts[1 * kB + 1] = 0.0f;
  b.valid[2 * kB + 1] = 0.0f;
  b.discounts[2 * kB + 1] = 0.0f;
  b.valid[2 * kB + 4] = 0.0f;
  b.discounts[2 * kB + 2] = 0.0f;
  return b;
}

Values values_of(const ho2::ParameterSet& p) {
  Values v;
  for (const ho2::Parameter& q : p) v[q.name] = q.value.cast<double>();
  return v;
}

Values grads_of(const ho2::ParameterSet& p) {
  Values v;
  for (const ho2::Parameter& q : p) v[q.name] = q.grad.cast<double>();
  return v;
}

std::vector<std::string> names_of(const Values& v) {
  std::vector<std::string> n;
  for (const auto& [k, m] : v) n.push_back(k);
  return n;
}

double metric(const ho2::Metrics& m, const std::string& name) {
  for (const auto& [k, v] : m)
    if (k == name) return v;
  FAIL("the optimizer reports no metric " << name);
  return 0;
}

// ---- the reference -----------------------------------------------------------------

double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }
double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }
// The duals' parameterisation (README, step 6): value softplus(p) + 1e-8.
double dual(double p) { return softplus(p) + 1e-8; }

// A network's weights in double precision as leaves of a double tape.
class DoubleNet {
 public:
  explicit DoubleNet(const Values& v) {
    for (const auto& [name, m] : v) set_.add(name, static_cast<int>(m.rows()), static_cast<int>(m.cols())).value = m;
  }
  VarD operator()(TapeD& tape, const std::string& name) { return tape.param(set_.get(name)); }
  Values grads() const {
    Values g;
    for (const ho2::ParameterD& p : set_) g[p.name] = p.grad;
    return g;
  }

 private:
  ho2::ParameterSetD set_;
};

// Torso of both networks (HO2 paper, Table 3): Linear, layer norm, tanh; then
// Linear, elu for the other layers (also after the last one).
VarD torso(TapeD& tape, DoubleNet& net, const std::string& prefix, VarD x, int layers) {
  x = ho2::linear(x, net(tape, prefix + ".0.weight"), net(tape, prefix + ".0.bias"));
  x = ho2::tanh(ho2::layer_norm(x, net(tape, prefix + ".norm.gain"), net(tape, prefix + ".norm.bias"), kLayerNormEps));
  for (int i = 1; i < layers; ++i) {
    const std::string l = prefix + "." + std::to_string(i);
    x = ho2::elu(ho2::linear(x, net(tape, l + ".weight"), net(tape, l + ".bias")));
  }
  return x;
}

const std::vector<std::string> kPolicyNames = {"options.mean.bias", "options.mean.weight", "options.scale.bias",
                                               "options.scale.weight", "torso.0.bias", "torso.0.weight",
                                               "torso.1.bias", "torso.1.weight", "torso.norm.bias",
                                               "torso.norm.gain"};
const std::vector<std::string> kCriticNames = {"critic.head.out.bias", "critic.head.out.weight",
                                               "critic.torso.0.bias",  "critic.torso.0.weight",
                                               "critic.torso.1.bias",  "critic.torso.1.weight",
                                               "critic.torso.norm.bias", "critic.torso.norm.gain"};

struct GaussianVars {
  VarD mean, stddev;  // rows x A
};

// The flat Gaussian head: mean = mid + half * tanh(x W_m + b_m) per action dimension,
// stddev = softplus(x W_s + b_s) * init_scale / log 2 + min_scale.
GaussianVars policy_forward(TapeD& tape, DoubleNet& net, const MatrixD& obs) {
  const VarD h = torso(tape, net, "torso", tape.constant(obs), 2);
  const VarD pre_mean = ho2::linear(h, net(tape, "options.mean.weight"), net(tape, "options.mean.bias"));
  const VarD pre_scale = ho2::linear(h, net(tape, "options.scale.weight"), net(tape, "options.scale.bias"));
  MatrixD half(obs.rows(), kAct), mid(obs.rows(), kAct);
  for (int a = 0; a < kAct; ++a) {
    half.col(a).setConstant(0.5 * (static_cast<double>(kHigh[a]) - kLow[a]));
    mid.col(a).setConstant(0.5 * (static_cast<double>(kHigh[a]) + kLow[a]));
  }
  GaussianVars out;
  out.mean = ho2::tanh(pre_mean) * tape.constant(half) + tape.constant(mid);
  out.stddev = ho2::softplus(pre_scale) * (kInitScale / std::log(2.0)) + kMinScale;
  return out;
}

// Q(s, a) of K = 1: input [s, tanh(a), 1], torso, one linear output.
VarD critic_forward(TapeD& tape, DoubleNet& net, const MatrixD& obs, const MatrixD& act) {
  MatrixD in(obs.rows(), kObs + kAct + 1);
  in.leftCols(kObs) = obs;
  in.middleCols(kObs, kAct) = act.array().tanh().matrix();
  in.col(kObs + kAct).setOnes();
  const VarD h = torso(tape, net, "critic.torso", tape.constant(in), 2);
  return ho2::linear(h, net(tape, "critic.head.out.weight"), net(tape, "critic.head.out.bias"));
}

// log N(a | m, s) of a diagonal Gaussian.
double log_normal(const double* a, const double* m, const double* s) {
  double lp = 0;
  for (int d = 0; d < kAct; ++d) {
    const double z = (a[d] - m[d]) / s[d];
    lp += -0.5 * z * z - std::log(s[d]) - 0.5 * std::log(2.0 * std::numbers::pi);
  }
  return lp;
}

struct Snapshot {
  Values policy, target_policy, critic, target_critic;
  double p_temperature = 0, p_mean = 0, p_cov = 0;  // dual log-parameters before the step
};

// The dual Adam state of the reference (README, step 6: one Adam step on each dual).
struct DualAdam {
  double m[3] = {0, 0, 0}, v[3] = {0, 0, 0};
  int t = 0;
  void step(double* p, const double* g) {
    ++t;
    const double c1 = 1 - std::pow(0.9, t), c2 = 1 - std::pow(0.999, t);
    for (int i = 0; i < 3; ++i) {
      m[i] = 0.9 * m[i] + 0.1 * g[i];
      v[i] = 0.999 * v[i] + 0.001 * g[i] * g[i];
      p[i] -= kDualLearningRate * (m[i] / c1) / (std::sqrt(v[i] / c2) + 1e-8);
      p[i] = std::max(p[i], -18.0);  // the floor
    }
  }
};

struct Reference {
  MatrixD weights;  // R1 x N
  double critic_loss = 0, policy_loss = 0, temperature = 0, temperature_loss = 0, kl_mean = 0, kl_cov = 0, q_mean = 0;
  double grad_norm_policy = 0, grad_norm_critic = 0;
  double dual_grad[3] = {0, 0, 0};  // d/dp of temperature, mean and cov duals
  Values policy_grad, critic_grad;
  double noise_mean = 0, noise_var = 0;  // of (a - mean_target) / stddev_target over all samples
  double fd_error_temperature = 0, fd_error_policy = 0;  // self-checks of the closed forms
};

enum class Target { Td0, NStep };

// M-step objective of the reference as a function of the online mean and stddev
// (R x A), and its closed-form gradients.
struct MStep {
  const MatrixD& mean_t;   // R x A target
  const MatrixD& std_t;
  const MatrixD& samples;  // N*R1 x A, sample j*R1 + r
  const MatrixD& q;        // R1 x N weights
  const std::vector<double>& w;  // R: valid / #valid
  double alpha_mu, alpha_sigma;

  // sum_tj w_t q_tj [log N(a_j | mu, sigma_t) + log N(a_j | mu_t, sigma)]
  double likelihood(const MatrixD& mu, const MatrixD& sd) const {
    double l = 0;
    for (int r = 0; r < kR; ++r) {
      if (w[r] == 0) continue;
      for (int j = 0; j < kN; ++j) {
        const double* a = samples.row(j * kR1 + r).data();
        l += w[r] * q(r, j) * (log_normal(a, mu.row(r).data(), std_t.row(r).data()) +
                               log_normal(a, mean_t.row(r).data(), sd.row(r).data()));
      }
    }
    return l;
  }
  // KL(N(mu_t, sigma_t) || N(mu, sigma_t)), mean over valid rows.
  double kl_mean(const MatrixD& mu) const {
    double k = 0;
    for (int r = 0; r < kR; ++r)
      for (int d = 0; d < kAct; ++d) {
        const double diff = mu(r, d) - mean_t(r, d);
        k += w[r] * diff * diff / (2 * std_t(r, d) * std_t(r, d));
      }
    return k;
  }
  // KL(N(mu_t, sigma_t) || N(mu_t, sigma)), mean over valid rows.
  double kl_cov(const MatrixD& sd) const {
    double k = 0;
    for (int r = 0; r < kR; ++r)
      for (int d = 0; d < kAct; ++d) {
        const double ratio = std_t(r, d) / sd(r, d);
        k += w[r] * (std::log(sd(r, d) / std_t(r, d)) + 0.5 * ratio * ratio - 0.5);
      }
    return k;
  }
  double total(const MatrixD& mu, const MatrixD& sd) const {
    return -likelihood(mu, sd) + alpha_mu * kl_mean(mu) + alpha_sigma * kl_cov(sd);
  }
  // d total / d mu and d total / d sigma.
  void gradients(const MatrixD& mu, const MatrixD& sd, MatrixD& g_mu, MatrixD& g_sd) const {
    g_mu.setZero(kR, kAct);
    g_sd.setZero(kR, kAct);
    for (int r = 0; r < kR; ++r) {
      if (w[r] == 0) continue;
      for (int d = 0; d < kAct; ++d) {
        const double st2 = std_t(r, d) * std_t(r, d), s = sd(r, d);
        double gm = alpha_mu * w[r] * (mu(r, d) - mean_t(r, d)) / st2;
        double gs = alpha_sigma * w[r] * (1 / s - st2 / (s * s * s));
        for (int j = 0; j < kN; ++j) {
          const double a = samples(j * kR1 + r, d);
          gm -= w[r] * q(r, j) * (a - mu(r, d)) / st2;
          const double e = a - mean_t(r, d);
          gs -= w[r] * q(r, j) * (e * e / (s * s * s) - 1 / s);
        }
        g_mu(r, d) = gm;
        g_sd(r, d) = gs;
      }
    }
  }
};

Reference reference_step(const ho2::SegmentBatch& batch, const Snapshot& snap, const ho2::Matrix& drawn,
                         Target target, int n_step) {
  Reference ref;
  const MatrixD obs = batch.observations.cast<double>();
  const MatrixD actions = batch.actions.cast<double>();
  const MatrixD samples = drawn.cast<double>();
  REQUIRE(samples.rows() == kN * kR1);
  REQUIRE(samples.cols() == kAct);
  double n_valid = 0;
  for (float v : batch.valid) n_valid += v;
  std::vector<double> w(kR);
  for (int r = 0; r < kR; ++r) w[r] = batch.valid[r] / n_valid;

  // 1. Target policy on all (T + 1) B observations.
  MatrixD mean_t, std_t;  // R1 x A
  {
    TapeD tape;
    tape.set_requires_grad(false);
    DoubleNet net(snap.target_policy);
    const GaussianVars g = policy_forward(tape, net, obs);
    mean_t = tape.value(g.mean);
    std_t = tape.value(g.stddev);
  }
  // The samples are a_j = mean_target + stddev_target * noise: the noise must look
  // standard normal (a sample from the wrong policy or with the variance as the
  // scale would not).
  {
    double s = 0, s2 = 0;
    for (int j = 0; j < kN; ++j)
      for (int r = 0; r < kR1; ++r)
        for (int d = 0; d < kAct; ++d) {
          const double z = (samples(j * kR1 + r, d) - mean_t(r, d)) / std_t(r, d);
          s += z;
          s2 += z * z;
        }
    const double n = kN * kR1 * kAct;
    ref.noise_mean = s / n;
    ref.noise_var = s2 / n - ref.noise_mean * ref.noise_mean;
  }

  // 2. Q_target of every sample (sample j * R1 + r belongs to state r).
  MatrixD q_target(kR1, kN);
  {
    TapeD tape;
    tape.set_requires_grad(false);
    DoubleNet net(snap.target_critic);
    MatrixD tiled(kN * kR1, kObs);
    for (int j = 0; j < kN; ++j) tiled.middleRows(j * kR1, kR1) = obs;
    const MatrixD q = tape.value(critic_forward(tape, net, tiled, samples));
    for (int j = 0; j < kN; ++j)
      for (int r = 0; r < kR1; ++r) q_target(r, j) = q(j * kR1 + r, 0);
  }

  // 3. Critic targets: V(s) = mean_j Q_target(s, a_j); the scaled reward.
  std::vector<double> value(kR1), reward(kR);
  for (int r = 0; r < kR1; ++r) value[r] = q_target.row(r).mean();
  for (int r = 0; r < kR; ++r) reward[r] = kRewardScale * batch.rewards(r, 0);
  std::vector<double> y(kR);
  for (int t = 0; t < kT; ++t)
    for (int b = 0; b < kB; ++b) {
      const int r = t * kB + b;
      if (target == Target::Td0) {
        y[r] = reward[r] + kGamma * batch.discounts[r] * value[r + kB];
        continue;
      }
      // n-step: sum_{k<m} gamma^k prod_{i<k} d_{t+i} r_{t+k} + gamma^m prod_{i<m} d_{t+i} V(s_{t+m}),
      // m = n cut at the segment's end and at the first padding step.
      double sum = 0, scale = 1;
      int m = 0;
      while (m < n_step && t + m < kT && batch.valid[(t + m) * kB + b] > 0) {
        sum += scale * reward[(t + m) * kB + b];
        scale *= kGamma * batch.discounts[(t + m) * kB + b];
        ++m;
      }
      y[r] = sum + scale * value[(t + m) * kB + b];
    }

  // 4. Critic: 1/2 mean squared error over valid rows of Q(s_t, a_t).
  {
    TapeD tape;
    DoubleNet net(snap.critic);
    const VarD q = critic_forward(tape, net, obs.topRows(kR), actions);
    const MatrixD& qv = tape.value(q);
    MatrixD dq(kR, 1);
    for (int r = 0; r < kR; ++r) {
      const double e = qv(r, 0) - y[r];
      ref.critic_loss += 0.5 * w[r] * e * e;
      ref.q_mean += w[r] * qv(r, 0);
      dq(r, 0) = w[r] * e;
    }
    tape.backward(ho2::sum(q * tape.constant(dq)));
    ref.critic_grad = net.grads();
  }

  // 5. E-step: g(eta) = eta eps + eta mean_t [logsumexp_j(Q_tj / eta) - log N] over the
  // valid states t < T, weights softmax_j(Q_tj / eta).
  const double eta = dual(snap.p_temperature);
  ref.temperature = eta;
  auto g_of = [&](double e, double* derivative) {
    double mean_lse = 0, mean_wq = 0;
    for (int r = 0; r < kR; ++r) {
      if (w[r] == 0) continue;
      const double top = q_target.row(r).maxCoeff();
      double z = 0, zq = 0;
      for (int j = 0; j < kN; ++j) {
        const double x = std::exp((q_target(r, j) - top) / e);
        z += x;
        zq += x * q_target(r, j);
      }
      mean_lse += w[r] * (top / e + std::log(z));
      mean_wq += w[r] * zq / z;
    }
    // dg/deta = eps + mean[lse - log N] + eta * d/deta mean[lse]; d lse / deta = -sum_j q_j Q_j / eta^2.
    if (derivative) *derivative = kEpsilon + (mean_lse - std::log(kN)) - mean_wq / e;
    return e * kEpsilon + e * (mean_lse - std::log(kN));
  };
  double dg = 0;
  ref.temperature_loss = g_of(eta, &dg);
  {
    const double h = 1e-5 * eta;
    const double fd = (g_of(eta + h, nullptr) - g_of(eta - h, nullptr)) / (2 * h);
    ref.fd_error_temperature = std::abs(fd - dg) / std::max(1.0, std::abs(dg));
  }
  ref.dual_grad[0] = dg * sigmoid(snap.p_temperature);
  ref.weights.resize(kR1, kN);
  for (int r = 0; r < kR1; ++r) {
    const double top = q_target.row(r).maxCoeff();
    double z = 0;
    for (int j = 0; j < kN; ++j) z += (ref.weights(r, j) = std::exp((q_target(r, j) - top) / eta));
    ref.weights.row(r) /= z;
  }

  // 6. M-step on the online policy, the multipliers held fixed.
  {
    TapeD tape;
    DoubleNet net(snap.policy);
    const GaussianVars g = policy_forward(tape, net, obs.topRows(kR));
    const MatrixD mu = tape.value(g.mean), sd = tape.value(g.stddev);
    const MatrixD mean_tr = mean_t.topRows(kR), std_tr = std_t.topRows(kR);
    const MStep m{mean_tr, std_tr, samples, ref.weights, w, dual(snap.p_mean), dual(snap.p_cov)};
    ref.policy_loss = -m.likelihood(mu, sd);
    ref.kl_mean = m.kl_mean(mu);
    ref.kl_cov = m.kl_cov(sd);
    MatrixD g_mu, g_sd;
    m.gradients(mu, sd, g_mu, g_sd);
    // Self-check of the closed forms against central differences of total().
    double worst = 0, scale = std::max(g_mu.cwiseAbs().maxCoeff(), g_sd.cwiseAbs().maxCoeff());
    for (int which = 0; which < 2; ++which)
      for (int r = 0; r < kR; ++r)
        for (int d = 0; d < kAct; ++d) {
          MatrixD lo_mu = mu, hi_mu = mu, lo_sd = sd, hi_sd = sd;
          const double h = 1e-6;
          (which == 0 ? lo_mu : lo_sd)(r, d) -= h;
          (which == 0 ? hi_mu : hi_sd)(r, d) += h;
          const double fd = (m.total(hi_mu, hi_sd) - m.total(lo_mu, lo_sd)) / (2 * h);
          worst = std::max(worst, std::abs(fd - (which == 0 ? g_mu : g_sd)(r, d)));
        }
    ref.fd_error_policy = worst / scale;
    tape.backward(ho2::sum(g.mean * tape.constant(g_mu)) + ho2::sum(g.stddev * tape.constant(g_sd)));
    ref.policy_grad = net.grads();
  }

  // 7. Dual gradients: alpha on alpha (eps - KL), through p: (eps - KL) sigmoid(p).
  ref.dual_grad[1] = (kEpsilonMu - ref.kl_mean) * sigmoid(snap.p_mean);
  ref.dual_grad[2] = (kEpsilonSigma - ref.kl_cov) * sigmoid(snap.p_cov);

  for (const Values* v : {&ref.policy_grad, &ref.critic_grad}) {
    double sq = 0;
    for (const auto& [k, m] : *v) sq += m.squaredNorm();
    (v == &ref.policy_grad ? ref.grad_norm_policy : ref.grad_norm_critic) = std::sqrt(sq);
  }
  return ref;
}

// ---- comparison ---------------------------------------------------------------------

// The worst relative difference of the step's scalars, for the log.
double g_worst_scalar = 0;

void check_scalar(const std::string& what, double actual, double expected, double atol = kAtol) {
  INFO(what << ": optimizer " << actual << ", reference " << expected << ", difference " << actual - expected);
  CHECK(std::abs(actual - expected) <= kRtol * std::abs(expected) + atol);
  if (expected != 0) g_worst_scalar = std::max(g_worst_scalar, std::abs(actual - expected) / std::abs(expected));
  if (std::getenv("HO2_REF_VERBOSE")) MESSAGE(what << " " << actual << " " << expected << " rel " << (actual - expected) / expected);
}

// max |actual - expected| <= kRtol * max |expected|; returns the worst ratio to
// max |expected|.
double check_tensor(const std::string& what, const MatrixD& actual, const MatrixD& expected) {
  REQUIRE(actual.rows() == expected.rows());
  REQUIRE(actual.cols() == expected.cols());
  const double scale = expected.cwiseAbs().maxCoeff();
  const double diff = (actual - expected).cwiseAbs().maxCoeff();
  INFO(what << ": max |optimizer - reference| " << diff << ", max |reference| " << scale);
  CHECK(scale > 0);
  CHECK(diff <= kRtol * scale);
  return scale > 0 ? diff / scale : 0;
}

struct Flat {
  ho2::EnvSpec env = flat_env();
  ho2::Settings policy_settings =
      resolve(ho2::kGaussianPolicySettings, "policy", {"torso=[16, 16]", "head=[]", "init_scale=0.4", "min_scale=0.01"});
  ho2::GaussianPolicy policy{policy_settings, env, 1};
  ho2::GaussianPolicy target{policy_settings, env, 2};
  ho2::Settings inference_settings{"inference"};
  std::unique_ptr<ho2::ForwardInference> inference;
  std::unique_ptr<ho2::MpoOptimizer> optimizer;

  explicit Flat(const std::vector<std::string>& settings) {
    inference_settings.set("action_conditioning", true);
    inference = std::make_unique<ho2::ForwardInference>(inference_settings);
    const ho2::OptimizerContext c{&env, &policy, &target, inference.get(), 5};
    optimizer = std::make_unique<ho2::MpoOptimizer>(resolve(ho2::mpo::kMpoSettings, "optimizer", settings), c);
  }
};

// Three steps on three batches: the first with online == target (KLs 0), the
// others after the online policy and critic moved away from their targets.
void run_differential(Target target, int n_step, const std::vector<std::string>& extra) {
  ho2::set_num_threads(1);
  Flat f(mpo_settings(extra));
  ho2::MpoOptimizer& opt = *f.optimizer;
  REQUIRE(names_of(values_of(f.policy.parameters())) == kPolicyNames);
  REQUIRE(names_of(values_of(opt.critic_parameters())) == kCriticNames);
  // The constructor copies the critic to the target critic, and target_period
  // (1000) keeps it there for the test: the target critic is the initial critic.
  const Values target_critic = values_of(opt.critic_parameters());
  const ho2::Parameter& temperature = opt.dual_parameters().get("dual.temperature");
  const ho2::Parameter& dual_mean = opt.dual_parameters().get("dual.mean");
  const ho2::Parameter& dual_cov = opt.dual_parameters().get("dual.cov");
  CHECK(dual(temperature.value(0, 0)) == doctest::Approx(kInitialTemperature).epsilon(1e-6));
  CHECK(dual(dual_mean.value(0, 0)) == doctest::Approx(kInitialDualMean).epsilon(1e-6));
  CHECK(dual(dual_cov.value(0, 0)) == doctest::Approx(kInitialDualCov).epsilon(1e-6));
  DualAdam adam;
  double p_ref[3] = {temperature.value(0, 0), dual_mean.value(0, 0), dual_cov.value(0, 0)};

  for (int step = 0; step < 3; ++step) {
    CAPTURE(step);
    const ho2::SegmentBatch batch = make_batch(100 + static_cast<std::uint64_t>(step));
    Snapshot snap;
    snap.policy = values_of(f.policy.parameters());
    snap.target_policy = values_of(f.target.parameters());
    snap.critic = values_of(opt.critic_parameters());
    snap.target_critic = target_critic;
    snap.p_temperature = temperature.value(0, 0);
    snap.p_mean = dual_mean.value(0, 0);
    snap.p_cov = dual_cov.value(0, 0);

    g_worst_scalar = 0;
    const ho2::Metrics m = opt.step(batch);
    const Reference ref = reference_step(batch, snap, opt.sample_actions(), target, n_step);

    // The reference's own closed forms against its central differences.
    CHECK(ref.fd_error_temperature < 1e-6);
    CHECK(ref.fd_error_policy < 1e-5);
    // The optimizer's samples look like draws of the target policy.
    INFO("sample noise mean " << ref.noise_mean << ", variance " << ref.noise_var);
    CHECK(std::abs(ref.noise_mean) < 0.4);
    CHECK(ref.noise_var > 0.6);
    CHECK(ref.noise_var < 1.5);

    // E-step weights of every state (R1 x N).
    const double worst_weights = check_tensor("E-step weights", opt.sample_weights().cast<double>(), ref.weights);

    check_scalar("critic_loss", metric(m, "critic_loss"), ref.critic_loss);
    check_scalar("q_mean", metric(m, "q_mean"), ref.q_mean);
    check_scalar("policy_loss", metric(m, "policy_loss"), ref.policy_loss);
    check_scalar("temperature", metric(m, "temperature"), ref.temperature);
    check_scalar("temperature_loss", metric(m, "temperature_loss"), ref.temperature_loss);
    if (step == 0) {
      // Online == target (copied at construction): 0 up to rounding. The online pass
      // (R rows) and the target pass (R1 rows) may differ in the last bit, and in float
      // log(s / s_t) + s_t^2 / (2 s^2) - 1/2 leaves ~1e-9 of a one-ulp difference
      // (1e-5 of epsilon_sigma); in double the reference's is ~1e-20 or less.
      CHECK(std::abs(metric(m, "kl_mean")) < 1e-8);
      CHECK(std::abs(metric(m, "kl_cov")) < 1e-8);
      CHECK(std::abs(ref.kl_mean) < 1e-20);
      CHECK(std::abs(ref.kl_cov) < 1e-14);
    } else {
      CHECK(ref.kl_mean > 1e-2 * kEpsilonMu);  // the trust-region terms matter here
      CHECK(ref.kl_cov > 1e-2 * kEpsilonSigma);
      check_scalar("kl_mean", metric(m, "kl_mean"), ref.kl_mean);
      check_scalar("kl_cov", metric(m, "kl_cov"), ref.kl_cov, kKlCovAtol);
    }
    for (const char* zero : {"kl_controller", "kl_termination", "dual_controller", "dual_termination",
                             "option_entropy", "termination_rate"})
      CHECK(metric(m, zero) == 0.0);
    check_scalar("grad_norm_policy", metric(m, "grad_norm_policy"), ref.grad_norm_policy);
    check_scalar("grad_norm_critic", metric(m, "grad_norm_critic"), ref.grad_norm_critic);

    // Raw gradients left in .grad (max_grad_norm = 0).
    const Values policy_grad = grads_of(f.policy.parameters());
    const Values critic_grad = grads_of(opt.critic_parameters());
    double worst = 0;
    for (const std::string& name : kPolicyNames)
      worst = std::max(worst, check_tensor("policy grad " + name, policy_grad.at(name), ref.policy_grad.at(name)));
    for (const std::string& name : kCriticNames)
      worst = std::max(worst, check_tensor("critic grad " + name, critic_grad.at(name), ref.critic_grad.at(name)));

    // Dual gradients (left in .grad by the dual step) and the duals after Adam.
    check_scalar("temperature dual gradient", temperature.grad(0, 0), ref.dual_grad[0]);
    check_scalar("mean dual gradient", dual_mean.grad(0, 0), ref.dual_grad[1]);
    check_scalar("cov dual gradient", dual_cov.grad(0, 0), ref.dual_grad[2], kKlCovAtol);
    adam.step(p_ref, ref.dual_grad);
    CHECK(std::abs(temperature.value(0, 0) - p_ref[0]) < 1e-5);
    CHECK(std::abs(dual_mean.value(0, 0) - p_ref[1]) < 1e-5);
    CHECK(std::abs(dual_cov.value(0, 0) - p_ref[2]) < 1e-5);
    check_scalar("dual_mean", metric(m, "dual_mean"), dual(p_ref[1]));
    check_scalar("dual_cov", metric(m, "dual_cov"), dual(p_ref[2]));
    MESSAGE("step " << step << ": E-step weights difference / scale " << worst_weights
                    << ", worst scalar relative difference " << g_worst_scalar
                    << ", worst gradient difference / tensor scale " << worst << ", kl_mean " << ref.kl_mean
                    << ", kl_cov " << ref.kl_cov);
    // Continue from the optimizer's float duals, so that rounding does not accumulate.
    p_ref[0] = temperature.value(0, 0);
    p_ref[1] = dual_mean.value(0, 0);
    p_ref[2] = dual_cov.value(0, 0);
  }
}

}  // namespace

TEST_CASE("flat MPO step agrees with an independent double-precision reference (TD(0) target)") {
  run_differential(Target::Td0, 0, {"critic_target=\"td0\""});
}

TEST_CASE("flat MPO step agrees with an independent double-precision reference (n-step target, n = 2)") {
  run_differential(Target::NStep, 2, {"critic_target=\"nstep\"", "n_step=2"});
}
