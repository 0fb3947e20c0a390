#pragma once
// MPO for flat, mixture (RHPO) and option (HO2) policies: HO2 paper, C.1 (E-step), C.2
// (M-step with the trust regions of Eq. 16) and the critic Q(s, a, o).
//
// One learner step on B replayed segments of T steps (replicated once per task):
//  1. target policy over all T + 1 observation steps, target option posterior
//     alpha_t (the inference engine); N samples per state: o_j ~ alpha_t,
//     a_j ~ pi_L_target(. | s_t, o_j); Q_target of every sample;
//  2. critic: regression on r_t + gamma E[Q_target(s_{t+1}, .)] (TD(0), n-step or
//     Retrace), the expectation being the mean over the samples of step t + 1;
//  3. E-step: temperature dual (Eq. 15), weights q_tj = softmax_j(Q_tj / eta);
//  4. M-step: maximise sum_tj q_tj [log pi_L(a_j | s_t, o_j) + log alpha_t(o_j)] of the
//     online policy through the online inference, the Gaussian decoupled (mean with
//     the target's stddev, stddev with the target's mean), minus alpha * KL for each
//     trust region (Lagrangian of Eq. 16, multipliers held fixed in this step);
//  5. duals: one Adam step on the temperature dual and on alpha * (epsilon - KL);
//  6. every target_period steps: online -> target for policy and critic.
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <vector>

#include "ho2/ad/adam.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/inference_engine.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/rng.hpp"
#include "mpo_settings.hpp"
#include "option_critic.hpp"
#include "task_replication.hpp"

namespace ho2 {

class MpoOptimizer final : public Optimizer {
 public:
  MpoOptimizer(const Settings& settings, const OptimizerContext& context);
  std::vector<MetricInfo> metric_info() const override;
  Metrics step(const SegmentBatch& batch) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in) override;

  // Read-only views of the last step's state, for tests (tests/test_mpo_reference.cpp).
  const Matrix& sample_actions() const { return sample_action_; }         // N*R1 x A, sample j*R1 + r
  const Matrix& sample_weights() const { return weights_; }               // R1 x N: the E-step's q_tj
  const ParameterSet& critic_parameters() const { return critic_params_; }  // values, last step's grads
  const ParameterSet& dual_parameters() const { return duals_; }          // log-parameters, last grads

 private:
  struct StepMetrics;  // the metrics of one step and their declaration (defined in the .cpp)

  void prepare_rows(const SegmentBatch& batch);
  void run_target_policy();
  void sample_and_evaluate(const Matrix& mean, const Matrix& stddev, const Matrix& log_alpha);
  void sample_block(int j, const Matrix& mean, const Matrix& stddev, Rng& rng);
  void evaluate_block(int j, Tape& tape);
  void compute_critic_targets(const Matrix& mean, const Matrix& stddev);
  void update_critic(StepMetrics& metrics);
  void temperature_and_weights(StepMetrics& metrics);
  void gather_weighted_samples();
  void update_policy(StepMetrics& metrics);
  void record_option_diagnostics(const Matrix& log_alpha, const PolicyOutput& out, StepMetrics& metrics) const;
  void update_duals();
  void sync_targets();
  void read_state(std::istream& in);

  mpo::MpoConfig config_;
  OptimizerContext context_;
  int num_options_;
  int num_tasks_;  // temperatures: one per task (1 for single-task specs)
  Rng rng_;
  std::int64_t steps_ = 0;

  ParameterSet critic_params_;
  ParameterSet target_critic_params_;
  ParameterSet duals_;  // log-parameters, see dual_variables.hpp
  std::unique_ptr<mpo::OptionCritic> critic_;
  std::unique_ptr<mpo::OptionCritic> target_critic_;
  std::unique_ptr<Adam> policy_adam_;
  std::unique_ptr<Adam> critic_adam_;
  std::unique_ptr<Adam> dual_adam_;

  // Tapes and buffers reused by every step (clear() keeps their memory). R = T*B
  // transition rows, R1 = (T+1)*B observation rows, N samples per state.
  Tape target_tape_;  // no-grad: target policy, target posterior (kept for the step)
  std::vector<std::unique_ptr<Tape>> sample_tapes_;  // no-grad, one per worker: target critic on E-step sample blocks
  Tape critic_tape_;
  Tape policy_tape_;
  mpo::LearnerRows rows_;
  Matrix row_weight_;                 // R x 1: valid / number of valid rows
  Matrix padded_actions_;             // R1 x A: a_T = 0, never read by a filter
  std::vector<int> padded_options_;   // R1
  Matrix target_mean_, target_stddev_, target_log_alpha_;  // first R rows of the target pass
  std::optional<Matrix> target_termination_logits_;
  Matrix alpha_;                      // R1 x K: the target posterior's probabilities
  std::vector<int> sample_option_;    // N*R1
  std::vector<int> sample_task_;      // N*R1
  Matrix sample_action_;              // N*R1 x A
  const Matrix* state_share_ = nullptr;  // on target_tape_: the target critic's state share (R1 x width)
  Matrix sample_q_;                   // R1 x N: Q_target(s_r, a_rj, o_rj)
  Matrix penalty_q_;                  // R1 x N: -||a - clip(a)||^2 (action penalty)
  std::vector<float> state_value_;    // R1: mean_j Q_target
  std::vector<float> q_taken_;        // R: Q_target at the replayed action (Retrace)
  std::vector<float> trace_;          // R: Retrace's c_t
  Matrix critic_target_;              // R x 1
  std::vector<float> task_weight_;    // R1: row weights of one task's dual
  std::vector<double> row_eta_;       // R1: temperature of each row's task
  std::vector<double> row_penalty_eta_;
  Matrix weights_;                    // R1 x N: q_tj (plus the penalty weights)
  Matrix penalty_weights_;            // R1 x N
  Matrix online_observations_;        // R x obs
  Matrix policy_action_;              // N*R x A: samples of steps < T, sample-major
  std::vector<int> policy_option_;    // N*R
  Matrix sample_weight_column_;       // N*R x 1: q_tj * row weight
  Matrix option_weight_;              // R x K: sum_j q_tj [o_j == o] * row weight
  std::vector<double> temperature_grad_;  // per task: d g / d log-parameter
  std::vector<double> penalty_grad_;
  // KLs of the last M-step, for the dual updates.
  double kl_mean_ = 0, kl_cov_ = 0, kl_controller_ = 0, kl_termination_ = 0;
};

}  // namespace ho2
