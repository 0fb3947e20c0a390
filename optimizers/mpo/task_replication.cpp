#include "task_replication.hpp"

#include <stdexcept>
#include <string>

namespace ho2::mpo {
namespace {

void check_batch(const SegmentBatch& in, const EnvSpec& env) {
  const auto T = static_cast<Eigen::Index>(in.steps), B = static_cast<Eigen::Index>(in.batch);
  const auto rows = static_cast<std::size_t>(T * B);
  const bool ok = T > 0 && B > 0 && in.observations.rows() == (T + 1) * B &&
                  in.observations.cols() == env.input_size() && in.actions.rows() == T * B &&
                  in.actions.cols() == env.action_size && in.rewards.rows() == T * B &&
                  in.rewards.cols() == env.num_tasks() && in.options.size() == rows && in.discounts.size() == rows &&
                  in.valid.size() == rows && in.tasks.size() == static_cast<std::size_t>(B) &&
                  (in.behaviour_log_probs.empty() || in.behaviour_log_probs.size() == rows);
  if (!ok)
    throw std::invalid_argument("mpo: segment batch of " + std::to_string(in.steps) + " x " + std::to_string(in.batch) +
                                " does not match its fields or the EnvSpec");
}

}  // namespace

void replicate_tasks(const SegmentBatch& in, const EnvSpec& env, LearnerRows& out) {
  check_batch(in, env);
  const int T = in.steps, B = in.batch;
  const int M = env.num_tasks() > 1 ? env.num_tasks() : 1;
  const int BM = B * M;
  out.steps = T;
  out.batch = BM;
  out.observations.resize(static_cast<Eigen::Index>(T + 1) * BM, env.input_size());
  out.actions.resize(static_cast<Eigen::Index>(T) * BM, env.action_size);
  const auto rows = static_cast<std::size_t>(T) * BM;
  out.reward.resize(rows);
  out.options.resize(rows);
  out.discounts.resize(rows);
  out.valid.resize(rows);
  out.behaviour_log_probs.resize(in.behaviour_log_probs.empty() ? 0 : rows);
  out.task.resize(static_cast<std::size_t>(T + 1) * BM);
  const ObservationGroup* task_group = M > 1 ? env.group("task") : nullptr;

  for (int t = 0; t <= T; ++t) {
    for (int m = 0; m < M; ++m) {
      for (int b = 0; b < B; ++b) {
        const int src = t * B + b;
        const int dst = t * BM + m * B + b;
        out.observations.row(dst) = in.observations.row(src);
        if (task_group != nullptr) {
          out.observations.row(dst).segment(task_group->offset, task_group->size).setZero();
          if (m < task_group->size) out.observations(dst, task_group->offset + m) = 1.0f;
        }
        out.task[static_cast<std::size_t>(dst)] = M > 1 ? m : in.tasks[static_cast<std::size_t>(b)];
        if (t == T) continue;
        const auto s = static_cast<std::size_t>(src), d = static_cast<std::size_t>(dst);
        out.actions.row(dst) = in.actions.row(src);
        out.reward[d] = in.rewards(src, M > 1 ? m : 0);
        out.options[d] = in.options[s];
        out.discounts[d] = in.discounts[s];
        out.valid[d] = in.valid[s];
        if (!out.behaviour_log_probs.empty()) out.behaviour_log_probs[d] = in.behaviour_log_probs[s];
      }
    }
  }
}

}  // namespace ho2::mpo
