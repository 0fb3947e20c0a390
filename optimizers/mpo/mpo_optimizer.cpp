#include "mpo_optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <iterator>
#include <numbers>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "critic_targets.hpp"
#include "dual_variables.hpp"
#include "ho2/ad/grad_clip.hpp"
#include "ho2/ad/parallel.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/options/option_math.hpp"
#include "ho2/threads.hpp"
#include "temperature.hpp"
#include "trust_region.hpp"

namespace ho2 {

// The metrics of one step. kFields is the one list of their names, meanings and
// order: metric_info() and list() are both read from it. Components a policy does
// not have (controller, terminations) stay 0.
struct MpoOptimizer::StepMetrics {
  double critic_loss = 0, policy_loss = 0, temperature = 0, temperature_loss = 0;
  double kl_mean = 0, kl_cov = 0, kl_controller = 0, kl_termination = 0;
  double dual_mean = 0, dual_cov = 0, dual_controller = 0, dual_termination = 0;
  double q_mean = 0, option_entropy = 0, termination_rate = 0, grad_norm_policy = 0, grad_norm_critic = 0;

  struct Field {
    const char* name;
    const char* meaning;
    double StepMetrics::*value;
  };
  static const Field kFields[];

  Metrics list() const;
};

constinit const MpoOptimizer::StepMetrics::Field MpoOptimizer::StepMetrics::kFields[] = {
    {"critic_loss", "critic regression loss: half the mean squared error to the target over valid rows",
     &StepMetrics::critic_loss},
    {"policy_loss", "M-step weighted negative log-likelihood (both decoupled halves)", &StepMetrics::policy_loss},
    {"temperature", "E-step temperature eta, mean over tasks", &StepMetrics::temperature},
    {"temperature_loss", "temperature dual g(eta), summed over tasks", &StepMetrics::temperature_loss},
    {"kl_mean", "KL of the Gaussian means, target vs online, before the step's update", &StepMetrics::kl_mean},
    {"kl_cov", "KL of the Gaussian stddevs, target vs online, before the step's update", &StepMetrics::kl_cov},
    {"kl_controller", "KL of the option posterior alpha_t, before the step's update (0: flat)",
     &StepMetrics::kl_controller},
    {"kl_termination", "KL of the termination Bernoullis, before the step's update (0: no terminations)",
     &StepMetrics::kl_termination},
    {"dual_mean", "Lagrange multiplier of the mean trust region", &StepMetrics::dual_mean},
    {"dual_cov", "Lagrange multiplier of the stddev trust region", &StepMetrics::dual_cov},
    {"dual_controller", "Lagrange multiplier of the option posterior trust region (0: flat)",
     &StepMetrics::dual_controller},
    {"dual_termination", "Lagrange multiplier of the termination trust region (0: no terminations)",
     &StepMetrics::dual_termination},
    {"q_mean", "online Q at the replayed transitions, mean over valid rows", &StepMetrics::q_mean},
    {"option_entropy", "mean entropy of the option posterior alpha_t (0: flat)", &StepMetrics::option_entropy},
    {"termination_rate", "mean beta(s_t, o_{t-1}) of the executed option, t >= 1 (0: no terminations)",
     &StepMetrics::termination_rate},
    {"grad_norm_policy", "global gradient norm of the policy before clipping", &StepMetrics::grad_norm_policy},
    {"grad_norm_critic", "global gradient norm of the critic before clipping", &StepMetrics::grad_norm_critic},
};

Metrics MpoOptimizer::StepMetrics::list() const {
  Metrics m;
  m.reserve(std::size(kFields));
  for (const Field& f : kFields) m.emplace_back(f.name, this->*f.value);
  return m;
}

std::vector<MetricInfo> MpoOptimizer::metric_info() const {
  // Every member of StepMetrics has its row in kFields.
  static_assert(std::size(StepMetrics::kFields) * sizeof(double) == sizeof(StepMetrics));
  std::vector<MetricInfo> info;
  for (const StepMetrics::Field& f : StepMetrics::kFields) info.push_back({f.name, f.meaning});
  return info;
}

namespace {

constexpr char kStateMagic[8] = {'H', 'O', '2', 'M', 'P', 'O', 'S', 'T'};
constexpr std::uint32_t kStateVersion = 1;

const OptimizerContext& checked(const OptimizerContext& c) {
  if (c.env == nullptr || c.policy == nullptr || c.target_policy == nullptr || c.inference == nullptr)
    throw std::invalid_argument("mpo: the optimizer context needs env, policy, target_policy and inference");
  return c;
}

double single(const Parameter& p) { return mpo::dual_value(p.value(0, 0)); }

template <class V>
void write_pod(std::ostream& out, const V& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(V));
}

template <class V>
V read_pod(std::istream& in) {
  V v{};
  if (!in.read(reinterpret_cast<char*>(&v), sizeof(V))) throw SerializationError("mpo state: truncated stream");
  return v;
}

// log N(a | mean, stddev) of option o's block in row r of a policy output.
double option_log_density(const Matrix& mean, const Matrix& stddev, Eigen::Index r, int o,
                          const Eigen::Ref<const Eigen::RowVectorXf>& action) {
  const Eigen::Index A = action.size();
  double lp = -0.5 * static_cast<double>(A) * std::log(2.0 * std::numbers::pi);
  for (Eigen::Index a = 0; a < A; ++a) {
    const double s = stddev(r, o * A + a);
    const double z = (action(a) - mean(r, o * A + a)) / s;
    lp -= 0.5 * z * z + std::log(s);
  }
  return lp;
}

}  // namespace

MpoOptimizer::MpoOptimizer(const Settings& settings, const OptimizerContext& context)
    : config_(mpo::read_mpo_config(settings)),
      context_(checked(context)),
      num_options_(context.policy->num_options()),
      num_tasks_(std::max(1, context.env->num_tasks())),
      rng_(context.seed) {
  if (config_.critic_torso.empty()) throw std::invalid_argument("mpo: critic_torso needs at least one layer");
  // The critic sees every observation group, camera images included (B.2).
  const mpo::CriticShape shape{context.env->observation_size, context.env->action_size, num_options_, num_tasks_,
                               config_.critic_torso, config_.critic_head, stacked_images(*context.env, {}),
                               config_.critic_conv};
  Rng init = rng_.split(1);
  critic_ = std::make_unique<mpo::OptionCritic>(critic_params_, shape, init);
  target_critic_ = std::make_unique<mpo::OptionCritic>(target_critic_params_, shape, init);
  target_critic_params_.copy_from(critic_params_);

  duals_.add(mpo::DualIndex::kTemperature, 1, num_tasks_).value.setConstant(mpo::dual_log_param(config_.initial_temperature));
  duals_.add(mpo::DualIndex::kPenaltyTemperature, 1, num_tasks_)
      .value.setConstant(mpo::dual_log_param(config_.initial_temperature));
  duals_.add(mpo::DualIndex::kMean, 1, 1).value.setConstant(mpo::dual_log_param(config_.initial_dual_mean));
  duals_.add(mpo::DualIndex::kCov, 1, 1).value.setConstant(mpo::dual_log_param(config_.initial_dual_cov));
  duals_.add(mpo::DualIndex::kController, 1, 1).value.setConstant(mpo::dual_log_param(config_.initial_dual_controller));
  duals_.add(mpo::DualIndex::kTermination, 1, 1)
      .value.setConstant(mpo::dual_log_param(config_.initial_dual_termination));

  // The target starts as the online policy: the first trust regions measure the
  // first update.
  context_.target_policy->parameters().copy_from(context_.policy->parameters());
  policy_adam_ = std::make_unique<Adam>(context_.policy->parameters(), AdamOptions{config_.policy_learning_rate});
  critic_adam_ = std::make_unique<Adam>(critic_params_, AdamOptions{config_.critic_learning_rate});
  dual_adam_ = std::make_unique<Adam>(duals_, AdamOptions{config_.dual_learning_rate});
  target_tape_.set_requires_grad(false);
  temperature_grad_.assign(static_cast<std::size_t>(num_tasks_), 0.0);
  penalty_grad_.assign(static_cast<std::size_t>(num_tasks_), 0.0);
}

Metrics MpoOptimizer::step(const SegmentBatch& batch) {
  if (config_.critic_target == mpo::CriticTarget::Retrace && batch.behaviour_log_probs.empty())
    throw std::invalid_argument("mpo: critic_target = \"retrace\" needs the batch's behaviour_log_probs");
  prepare_rows(batch);
  run_target_policy();
  StepMetrics metrics;
  // The critic's regression and the E/M-steps read only the target pass and their
  // own parameters (each writes its own metrics), so with two or more kernel
  // threads they run side by side, each single-threaded: one fork/join for both
  // instead of one per op of two small (B-row) networks.
  parallel_items(2, std::min(num_threads(), 2), [&](int part, int) {
    if (part == 0) {
      update_critic(metrics);
    } else {
      temperature_and_weights(metrics);
      update_policy(metrics);
    }
  });
  update_duals();
  metrics.dual_mean = single(duals_.get(mpo::DualIndex::kMean));
  metrics.dual_cov = single(duals_.get(mpo::DualIndex::kCov));
  if (num_options_ > 1) metrics.dual_controller = single(duals_.get(mpo::DualIndex::kController));
  if (target_termination_logits_) metrics.dual_termination = single(duals_.get(mpo::DualIndex::kTermination));
  ++steps_;
  if (steps_ % config_.target_period == 0) sync_targets();
  return metrics.list();
}

void MpoOptimizer::prepare_rows(const SegmentBatch& batch) {
  mpo::replicate_tasks(batch, *context_.env, rows_);
  const int T = rows_.steps, B = rows_.batch, R = T * B;
  // Adam moves every weight by about the learning rate per step whatever the
  // gradient's size, so a critic whose values are in the thousands (goto_targets'
  // +60 per step, HO2 paper, B.4) needs many more steps than one in units of ~1:
  // scale the rewards.
  if (config_.reward_scale != 1.0)
    for (float& r : rows_.reward) r *= static_cast<float>(config_.reward_scale);
  double valid = 0;
  for (float v : rows_.valid) valid += v;
  const float inv = valid > 0 ? static_cast<float>(1.0 / valid) : 0.0f;
  row_weight_.resize(R, 1);
  for (int r = 0; r < R; ++r) row_weight_(r, 0) = rows_.valid[static_cast<std::size_t>(r)] * inv;

  // The target posterior runs over T + 1 steps so that the last transition can
  // bootstrap from alpha_T. A filtering posterior at step t reads actions up to
  // a_{t-1} only, so the padded a_T is never used.
  padded_actions_.resize(static_cast<Eigen::Index>(R + B), rows_.actions.cols());
  padded_actions_.topRows(R) = rows_.actions;
  padded_actions_.bottomRows(B).setZero();
  padded_options_.assign(rows_.options.begin(), rows_.options.end());
  padded_options_.insert(padded_options_.end(), rows_.options.end() - B, rows_.options.end());
}

void MpoOptimizer::run_target_policy() {
  const int T = rows_.steps, B = rows_.batch, R = T * B;
  target_tape_.clear();
  const PolicyOutput out = context_.target_policy->forward(target_tape_, rows_.observations, rows_.task);
  SegmentInput input;
  input.steps = T + 1;
  input.batch = B;
  input.policy = &out;
  input.actions = &padded_actions_;
  input.executed_options = padded_options_;
  input.rng = &rng_;
  const Var log_alpha = context_.inference->log_posterior(target_tape_, input);
  const Matrix& mean = target_tape_.value(out.mean);
  const Matrix& stddev = target_tape_.value(out.stddev);
  const Matrix& la = target_tape_.value(log_alpha);
  target_mean_ = mean.topRows(R);
  target_stddev_ = stddev.topRows(R);
  target_log_alpha_ = la.topRows(R);
  if (out.termination_logits)
    target_termination_logits_ = target_tape_.value(*out.termination_logits).topRows(R);
  else
    target_termination_logits_.reset();
  sample_and_evaluate(mean, stddev, la);
  compute_critic_targets(mean, stddev);
}

// Draw j of every state into samples j * R1 .. (j + 1) * R1 - 1.
void MpoOptimizer::sample_block(int j, const Matrix& mean, const Matrix& stddev, Rng& rng) {
  const int R1 = static_cast<int>(mean.rows());
  const int K = num_options_, A = context_.env->action_size;
  const auto first = static_cast<Eigen::Index>(j) * R1;
  // The block's standard normal noise in bulk, then a = mean_o + stddev_o * noise.
  auto block = sample_action_.middleRows(first, R1);
  rng.fill_normal(std::span<float>(block.data(), static_cast<std::size_t>(block.size())));
  for (int r = 0; r < R1; ++r) {
    const std::size_t s = static_cast<std::size_t>(first) + r;
    const int o = K == 1 ? 0 : rng.categorical(std::span<const float>(alpha_.row(r).data(), static_cast<std::size_t>(K)));
    sample_option_[s] = o;
    sample_task_[s] = rows_.task[static_cast<std::size_t>(r)];
    for (int a = 0; a < A; ++a) block(r, a) = mean(r, o * A + a) + stddev(r, o * A + a) * block(r, a);
  }
}

// Q_target of draw j's samples into column j of sample_q_.
void MpoOptimizer::evaluate_block(int j, Tape& tape) {
  const int R1 = static_cast<int>(rows_.observations.rows());
  tape.clear();
  const auto first = static_cast<std::size_t>(j) * R1;
  const Var actions = tape.constant_expr(sample_action_.middleRows(static_cast<Eigen::Index>(first), R1));
  const Var q = target_critic_->from_state_share(
      tape.constant_ref(*state_share_), actions,
      std::span<const int>(sample_option_).subspan(first, static_cast<std::size_t>(R1)),
      std::span<const int>(sample_task_).subspan(first, static_cast<std::size_t>(R1)));
  sample_q_.col(j) = tape.value(q).col(0);
}

// E-step samples (HO2 paper, C.1) and their target Q: o_j ~ alpha_t,
// a_j ~ pi_L_target(. | s_t, o_j) for every state of the T + 1 steps, stored
// sample-major (sample s = j * R1 + r), then Q_target of every sample; the
// per-state mean is the bootstrap value E_pi Q_target.
//
// The work goes one draw j at a time: block j's samples belong to states
// 0 .. R1 - 1 in order, so every block reads the states' share of the critic's first
// layer (computed once, not once per sample: BasicMlp::leading) as it is, and
// its R1-row activations stay in cache instead of streaming N * R1-row matrices
// through memory; every block has the same shape, so a tape's buffers are reused
// without reallocation. The blocks are independent: with several kernel threads
// each thread takes whole blocks on a tape of its own (one fork/join per step
// instead of one per op, single-threaded products). Block j draws from its own
// stream of this step's key, so the samples do not depend on the thread count.
void MpoOptimizer::sample_and_evaluate(const Matrix& mean, const Matrix& stddev, const Matrix& log_alpha) {
  const int R1 = static_cast<int>(mean.rows());
  const int N = config_.action_samples;
  const auto S = static_cast<std::size_t>(N) * R1;
  sample_option_.resize(S);
  sample_task_.resize(S);
  sample_action_.resize(static_cast<Eigen::Index>(S), context_.env->action_size);
  alpha_ = log_alpha.array().exp();
  const Rng step_streams(rng_.next());
  const int workers = std::clamp(num_threads(), 1, N);
  while (static_cast<int>(sample_tapes_.size()) < workers) {
    sample_tapes_.push_back(std::make_unique<Tape>());
    sample_tapes_.back()->set_requires_grad(false);
  }
  sample_q_.resize(R1, N);
  state_share_ = &target_tape_.value(target_critic_->state_share(target_tape_.constant_ref(rows_.observations)));
  parallel_items(N, workers, [&](int j, int worker) {
    Rng rng = step_streams.split(static_cast<std::uint64_t>(j));
    sample_block(j, mean, stddev, rng);
    evaluate_block(j, *sample_tapes_[static_cast<std::size_t>(worker)]);
  });
  state_value_.resize(static_cast<std::size_t>(R1));
  for (int r = 0; r < R1; ++r) state_value_[static_cast<std::size_t>(r)] = sample_q_.row(r).mean();

  if (config_.critic_target != mpo::CriticTarget::Retrace) return;
  const int R = rows_.steps * rows_.batch;
  const Var taken = (*target_critic_)(target_tape_.constant_expr(rows_.observations.topRows(R)),
                                      target_tape_.constant(rows_.actions), rows_.options,
                                      std::span<const int>(rows_.task).first(static_cast<std::size_t>(R)));
  const Matrix& tv = target_tape_.value(taken);
  q_taken_.assign(tv.data(), tv.data() + R);
}

void MpoOptimizer::compute_critic_targets(const Matrix& mean, const Matrix& stddev) {
  const mpo::SegmentLayout seg{rows_.steps, rows_.batch};
  const int R = seg.steps * seg.batch;
  critic_target_.resize(R, 1);
  const std::span<float> y(critic_target_.data(), static_cast<std::size_t>(R));
  const auto gamma = static_cast<float>(config_.gamma);
  switch (config_.critic_target) {
    case mpo::CriticTarget::Td0:
      mpo::td0_targets<float>(seg, rows_.reward, rows_.discounts, state_value_, gamma, y);
      break;
    case mpo::CriticTarget::NStep:
      mpo::nstep_targets<float>(seg, rows_.reward, rows_.discounts, rows_.valid, state_value_, gamma, config_.n_step, y);
      break;
    case mpo::CriticTarget::Retrace: {
      // c_t = lambda min(1, pi_L_target(a_t | s_t, o_t) / mu(a_t | s_t, o_t)) on the
      // executed option (the behaviour density the actors record).
      trace_.resize(static_cast<std::size_t>(R));
      for (int r = 0; r < R; ++r) {
        const auto i = static_cast<std::size_t>(r);
        const double lp = option_log_density(mean, stddev, r, rows_.options[i], rows_.actions.row(r));
        const double ratio = std::exp(std::min(0.0, lp - static_cast<double>(rows_.behaviour_log_probs[i])));
        trace_[i] = static_cast<float>(config_.retrace_lambda * ratio);
      }
      mpo::retrace_targets<float>(seg, rows_.reward, rows_.discounts, rows_.valid, state_value_, q_taken_, trace_,
                                  gamma, y);
      break;
    }
  }
}

void MpoOptimizer::update_critic(StepMetrics& metrics) {
  const int R = rows_.steps * rows_.batch;
  critic_tape_.clear();
  const Var obs = critic_tape_.constant_expr(rows_.observations.topRows(R));
  const Var q = (*critic_)(obs, critic_tape_.constant(rows_.actions), rows_.options,
                           std::span<const int>(rows_.task).first(static_cast<std::size_t>(R)));
  const Var w = critic_tape_.constant(row_weight_);
  const Var loss = sum(square(q - critic_tape_.constant(critic_target_)) * w) * 0.5f;
  critic_params_.zero_grad();
  critic_tape_.backward(loss);
  metrics.grad_norm_critic = config_.max_grad_norm > 0 ? clip_grad_norm(critic_params_, config_.max_grad_norm)
                                                       : grad_norm(critic_params_);
  critic_adam_->step();
  metrics.critic_loss = critic_tape_.value(loss)(0, 0);
  metrics.q_mean = critic_tape_.value(q).col(0).dot(row_weight_.col(0));
}

// E-step (paper, C.1): one dual per task over that task's valid states, then the
// detached weights with the current temperatures (the dual step follows in
// update_duals, in parallel with the policy step, as in the paper's C.2).
void MpoOptimizer::temperature_and_weights(StepMetrics& metrics) {
  const int R = rows_.steps * rows_.batch;
  const int R1 = static_cast<int>(sample_q_.rows());
  const Parameter& temperature = duals_.get(mpo::DualIndex::kTemperature);
  const Parameter& penalty_temperature = duals_.get(mpo::DualIndex::kPenaltyTemperature);
  if (config_.action_penalty) {
    // MO-MPO's action-bound objective: Q_penalty = -||a - clip(a)||^2 per sample.
    const int A = context_.env->action_size;
    const auto& low = context_.env->action_low;
    const auto& high = context_.env->action_high;
    penalty_q_.resize(R1, sample_q_.cols());
    for (Eigen::Index j = 0; j < sample_q_.cols(); ++j) {
      for (int r = 0; r < R1; ++r) {
        const Eigen::Index s = j * R1 + r;
        float d2 = 0;
        for (int a = 0; a < A; ++a) {
          const float x = sample_action_(s, a);
          const float excess = x - std::clamp(x, low[static_cast<std::size_t>(a)], high[static_cast<std::size_t>(a)]);
          d2 += excess * excess;
        }
        penalty_q_(r, j) = -d2;
      }
    }
  }
  task_weight_.assign(static_cast<std::size_t>(R1), 0.0f);
  row_eta_.resize(static_cast<std::size_t>(R1));
  row_penalty_eta_.resize(static_cast<std::size_t>(R1));
  double eta_sum = 0;
  for (int m = 0; m < num_tasks_; ++m) {
    double count = 0;
    for (int r = 0; r < R; ++r)
      if (rows_.task[static_cast<std::size_t>(r)] == m) count += rows_.valid[static_cast<std::size_t>(r)];
    for (int r = 0; r < R; ++r) {
      const auto i = static_cast<std::size_t>(r);
      task_weight_[i] = rows_.task[i] == m && count > 0 ? static_cast<float>(rows_.valid[i] / count) : 0.0f;
    }
    const double p = temperature.value(0, m);
    const double eta = mpo::dual_value(p);
    const mpo::DualEvaluation g = mpo::temperature_dual(sample_q_, task_weight_, eta, config_.epsilon);
    temperature_grad_[static_cast<std::size_t>(m)] = count > 0 ? g.derivative * mpo::dual_slope(p) : 0.0;
    if (count > 0) metrics.temperature_loss += g.value;
    eta_sum += eta;
    if (config_.action_penalty) {
      const double pp = penalty_temperature.value(0, m);
      const mpo::DualEvaluation gp =
          mpo::temperature_dual(penalty_q_, task_weight_, mpo::dual_value(pp), config_.epsilon_penalty);
      penalty_grad_[static_cast<std::size_t>(m)] = count > 0 ? gp.derivative * mpo::dual_slope(pp) : 0.0;
    }
  }
  metrics.temperature = eta_sum / num_tasks_;
  for (int r = 0; r < R1; ++r) {
    const auto i = static_cast<std::size_t>(r);
    row_eta_[i] = mpo::dual_value(temperature.value(0, rows_.task[i]));
    row_penalty_eta_[i] = mpo::dual_value(penalty_temperature.value(0, rows_.task[i]));
  }
  mpo::sample_weights(sample_q_, row_eta_, weights_);
  if (config_.action_penalty) {
    mpo::sample_weights(penalty_q_, row_penalty_eta_, penalty_weights_);
    weights_ += penalty_weights_;  // the objectives' weighted likelihoods add up (MO-MPO)
  }
}

// Samples of the steps < T in the sample-major layout of option_log_prob, their
// weights q_tj / #valid, and the same weights summed per sampled option.
void MpoOptimizer::gather_weighted_samples() {
  const int R = rows_.steps * rows_.batch, R1 = R + rows_.batch;
  const int N = config_.action_samples, K = num_options_;
  policy_action_.resize(static_cast<Eigen::Index>(N) * R, sample_action_.cols());
  policy_option_.resize(static_cast<std::size_t>(N) * R);
  sample_weight_column_.resize(static_cast<Eigen::Index>(N) * R, 1);
  option_weight_.setZero(R, K);
  for (int j = 0; j < N; ++j) {
    policy_action_.middleRows(static_cast<Eigen::Index>(j) * R, R) =
        sample_action_.middleRows(static_cast<Eigen::Index>(j) * R1, R);
    for (int r = 0; r < R; ++r) {
      const std::size_t s = static_cast<std::size_t>(j) * R + r;
      const int o = sample_option_[static_cast<std::size_t>(j) * R1 + r];
      const float w = weights_(r, j) * row_weight_(r, 0);
      policy_option_[s] = o;
      sample_weight_column_(static_cast<Eigen::Index>(s), 0) = w;
      option_weight_(r, o) += w;
    }
  }
}

// M-step (paper, C.2, Eq. 16) with the multipliers held fixed.
void MpoOptimizer::update_policy(StepMetrics& metrics) {
  const int T = rows_.steps, B = rows_.batch, R = T * B;
  const int K = num_options_;
  const std::span<const int> task = std::span<const int>(rows_.task).first(static_cast<std::size_t>(R));
  gather_weighted_samples();

  policy_tape_.clear();
  online_observations_ = rows_.observations.topRows(R);
  const PolicyOutput out = context_.policy->forward(policy_tape_, online_observations_, task);
  SegmentInput input;
  input.steps = T;
  input.batch = B;
  input.policy = &out;
  input.actions = &rows_.actions;
  input.executed_options = rows_.options;
  input.rng = &rng_;
  const Var log_alpha = context_.inference->log_posterior(policy_tape_, input);

  Tape& tape = policy_tape_;
  const Var mean_t = tape.constant(target_mean_);
  const Var std_t = tape.constant(target_stddev_);
  const Var actions = tape.constant(policy_action_);
  // Decoupled likelihood: the mean learns with the target's stddev and the stddev
  // with the target's mean, so each gets the gradient of its own half of T_L.
  const Var lp_mean = gather_entries(option_log_prob(out.mean, std_t, actions, K), policy_option_);
  const Var lp_std = gather_entries(option_log_prob(mean_t, out.stddev, actions, K), policy_option_);
  Var likelihood = sum((lp_mean + lp_std) * tape.constant(sample_weight_column_));
  if (K > 1) likelihood = likelihood + sum(log_alpha * tape.constant(option_weight_));
  const Var policy_loss = -likelihood;

  const Var rw = tape.constant(row_weight_);
  const Var kl_mean = mpo::masked_mean(mpo::gaussian_mean_kl(out.mean, mean_t, std_t, K), rw);
  const Var kl_cov = mpo::masked_mean(mpo::gaussian_cov_kl(mean_t, out.stddev, std_t, K), rw);
  Var total = policy_loss + kl_mean * static_cast<float>(single(duals_.get(mpo::DualIndex::kMean))) +
              kl_cov * static_cast<float>(single(duals_.get(mpo::DualIndex::kCov)));
  std::optional<Var> kl_controller, kl_termination;
  if (K > 1) {
    kl_controller = mpo::masked_mean(mpo::categorical_kl(log_alpha, tape.constant(target_log_alpha_)), rw);
    total = total + *kl_controller * static_cast<float>(single(duals_.get(mpo::DualIndex::kController)));
  }
  if (out.termination_logits && target_termination_logits_) {
    kl_termination =
        mpo::masked_mean(mpo::bernoulli_kl(*out.termination_logits, tape.constant(*target_termination_logits_)), rw);
    total = total + *kl_termination * static_cast<float>(single(duals_.get(mpo::DualIndex::kTermination)));
  }

  ParameterSet& params = context_.policy->parameters();
  params.zero_grad();
  tape.backward(total);
  metrics.grad_norm_policy =
      config_.max_grad_norm > 0 ? clip_grad_norm(params, config_.max_grad_norm) : grad_norm(params);
  policy_adam_->step();

  metrics.policy_loss = tape.value(policy_loss)(0, 0);
  kl_mean_ = metrics.kl_mean = tape.value(kl_mean)(0, 0);
  kl_cov_ = metrics.kl_cov = tape.value(kl_cov)(0, 0);
  kl_controller_ = metrics.kl_controller = kl_controller ? tape.value(*kl_controller)(0, 0) : 0.0;
  kl_termination_ = metrics.kl_termination = kl_termination ? tape.value(*kl_termination)(0, 0) : 0.0;
  record_option_diagnostics(tape.value(log_alpha), out, metrics);
}

// Diagnostics: entropy of alpha_t, and beta(s_t, o_{t-1}) of the executed option.
void MpoOptimizer::record_option_diagnostics(const Matrix& la, const PolicyOutput& out, StepMetrics& metrics) const {
  const int B = rows_.batch, R = rows_.steps * B, K = num_options_;
  const Tape& tape = policy_tape_;
  double entropy = 0;
  for (int r = 0; r < R; ++r)
    if (row_weight_(r, 0) > 0)
      entropy -= row_weight_(r, 0) * (la.row(r).array().exp() * la.row(r).array().max(-80.0f)).sum();
  metrics.option_entropy = K > 1 ? entropy : 0.0;
  if (out.termination_logits) {
    const Matrix& logits = tape.value(*out.termination_logits);
    double rate = 0, count = 0;
    for (int r = B; r < R; ++r) {
      const auto i = static_cast<std::size_t>(r);
      if (rows_.valid[i] <= 0) continue;
      rate += 1.0 / (1.0 + std::exp(-static_cast<double>(logits(r, rows_.options[i - static_cast<std::size_t>(B)]))));
      count += 1;
    }
    metrics.termination_rate = count > 0 ? rate / count : 0.0;
  }
}

// Gradient steps on the duals: the temperature on g(eta) (Eq. 15), every multiplier
// on alpha * (epsilon - KL) (Eq. 16), so alpha grows while its KL exceeds epsilon.
void MpoOptimizer::update_duals() {
  auto set = [&](const char* name, double epsilon, double kl) {
    Parameter& p = duals_.get(name);
    p.grad(0, 0) = static_cast<float>((epsilon - kl) * mpo::dual_slope(p.value(0, 0)));
  };
  duals_.zero_grad();
  Parameter& temperature = duals_.get(mpo::DualIndex::kTemperature);
  Parameter& penalty = duals_.get(mpo::DualIndex::kPenaltyTemperature);
  for (int m = 0; m < num_tasks_; ++m) {
    temperature.grad(0, m) = static_cast<float>(temperature_grad_[static_cast<std::size_t>(m)]);
    if (config_.action_penalty) penalty.grad(0, m) = static_cast<float>(penalty_grad_[static_cast<std::size_t>(m)]);
  }
  set(mpo::DualIndex::kMean, config_.epsilon_mu, kl_mean_);
  set(mpo::DualIndex::kCov, config_.epsilon_sigma, kl_cov_);
  if (num_options_ > 1) set(mpo::DualIndex::kController, config_.epsilon_alpha, kl_controller_);
  if (target_termination_logits_) set(mpo::DualIndex::kTermination, config_.epsilon_t, kl_termination_);
  dual_adam_->step();
  mpo::floor_duals(duals_);
}

void MpoOptimizer::sync_targets() {
  context_.target_policy->parameters().copy_from(context_.policy->parameters());
  target_critic_params_.copy_from(critic_params_);
}

// Layout: magic, version, step counter, RNG state, then tensor archives of the
// critic, target critic, target policy, duals and the three Adam states.
void MpoOptimizer::save(std::ostream& out) const {
  out.write(kStateMagic, sizeof kStateMagic);
  write_pod(out, kStateVersion);
  write_pod(out, steps_);
  for (std::uint64_t word : rng_.state()) write_pod(out, word);
  save_parameters(critic_params_, out);
  save_parameters(target_critic_params_, out);
  save_parameters(context_.target_policy->parameters(), out);
  save_parameters(duals_, out);
  policy_adam_->save(out);
  critic_adam_->save(out);
  dual_adam_->save(out);
  if (!out) throw SerializationError("mpo state: write failed");
}

void MpoOptimizer::load(std::istream& in) {
  // Every part is validated as it is read; when a stream fails half-way the state
  // from before the call is restored, so a failed load changes nothing.
  std::stringstream backup;
  save(backup);
  try {
    read_state(in);
  } catch (...) {
    read_state(backup);
    throw;
  }
}

void MpoOptimizer::read_state(std::istream& in) {
  char magic[sizeof kStateMagic];
  if (!in.read(magic, sizeof magic)) throw SerializationError("mpo state: truncated stream");
  if (std::memcmp(magic, kStateMagic, sizeof magic) != 0) throw SerializationError("mpo state: not an mpo optimizer state");
  if (read_pod<std::uint32_t>(in) != kStateVersion) throw SerializationError("mpo state: unsupported version");
  const auto steps = read_pod<std::int64_t>(in);
  // 2^53: no run gets there, and step() can count on from it without overflowing.
  if (steps < 0 || steps > std::int64_t(1) << 53) throw SerializationError("mpo state: implausible step count");
  std::array<std::uint64_t, 4> state{};
  for (auto& word : state) word = read_pod<std::uint64_t>(in);
  if (std::all_of(state.begin(), state.end(), [](std::uint64_t w) { return w == 0; }))
    throw SerializationError("mpo state: invalid RNG state");
  load_parameters(critic_params_, in);
  load_parameters(target_critic_params_, in);
  load_parameters(context_.target_policy->parameters(), in);
  load_parameters(duals_, in);
  policy_adam_->load(in);
  critic_adam_->load(in);
  dual_adam_->load(in);
  rng_.set_state(state);
  steps_ = steps;
}

}  // namespace ho2
