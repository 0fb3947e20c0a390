#include "learner.hpp"

#include <iostream>
#include <sstream>

#include "ho2/ad/parameter_set.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/errors.hpp"
#include "ho2/runtime/transfer.hpp"

namespace ho2 {

void load_checkpoint_parameters(ParameterSet& parameters, const std::string& blob, const char* what) {
  std::istringstream in(blob);
  try {
    load_parameters(parameters, in);
  } catch (const SerializationError& e) {
    throw CheckpointError(std::string("the checkpoint's ") + what + " does not fit this experiment's policy: " + e.what());
  }
}

Learner::Learner(const Experiment& experiment, const ReplayBuffer& replay, RunNormalization& normalization,
                 bool resuming)
    : experiment_(experiment), replay_(replay), normalization_(normalization),
      segment_length_(static_cast<int>(experiment.config().runner.get_int("segment_length"))),
      batch_size_(static_cast<int>(experiment.config().runner.get_int("batch_size"))),
      plugin_(experiment.config().optimizer.plugin), policy_(experiment.make_policy()),
      target_policy_(experiment.make_policy()), inference_(experiment.make_inference()),
      rng_(Rng(experiment.seed()).split(0x1ea7)) {
  const TransferResult t = apply_transfer(experiment.config().transfer, policy_->parameters(), resuming);
  if (!t.checkpoint.empty())
    std::cerr << "transfer: " << t.taken.size() << " parameters from " << t.checkpoint.string()
              << (t.frozen ? " (frozen)\n" : " (fine-tuned)\n");
  if (!resuming) normalization_.adopt(t);
  target_policy_->parameters().copy_from(policy_->parameters());
  optimizer_ = experiment.make_optimizer(experiment.optimizer_context(*policy_, *target_policy_, *inference_));
  metric_info_ = optimizer_->metric_info();
}

void Learner::step(Watchdog& watchdog, std::size_t place, FirstFailure* failure) {
  std::lock_guard lock(step_mutex_);
  try {
    step_locked(watchdog, place);
  } catch (...) {
    if (failure) failure->capture_current();
    throw;
  }
}

void Learner::step_locked(Watchdog& watchdog, std::size_t place) {
  replay_.sample(segment_length_, batch_size_, rng_, batch_);
  normalization_.normalize_batch(batch_.observations);
  const std::int64_t step = steps_ + 1;
  Metrics m;
  try {
    const Watchdog::Call call(watchdog, place, step);
    m = optimizer_->step(batch_);
  } catch (const std::exception& e) {
    throw plugin_threw(at(step), "optimizer", plugin_, "step", e);
  }
  if (const std::string why = non_finite_step(m, policy_->parameters(), target_policy_->parameters()); !why.empty())
    throw PluginFault(at(step) + ": optimizer plugin '" + plugin_ + "' " + why);
  {
    std::lock_guard metrics_lock(metrics_mutex_);
    for (const auto& [k, v] : m) metric_sums_[k] += v;
    ++metric_count_;
  }
  ++steps_;
}

void Learner::publish(PolicyStore& store) const {
  store.publish(policy_->parameters(), normalization_.policy_scaling(), steps_.load());
}

std::map<std::string, double> Learner::take_metric_means() {
  std::lock_guard lock(metrics_mutex_);
  std::map<std::string, double> means;
  // Only the declared metrics: an undeclared name cannot overwrite a runtime column.
  for (const MetricInfo& info : metric_info_)
    if (const auto it = metric_sums_.find(info.name); it != metric_sums_.end())
      means[info.name] = it->second / static_cast<double>(std::max<std::int64_t>(1, metric_count_));
  metric_sums_.clear();
  metric_count_ = 0;
  return means;
}

void Learner::save(CheckpointState& state, const FirstFailure& failure) {
  {
    std::lock_guard lock(step_mutex_);  // a consistent learner: no step in flight
    // Its counter and random stream with its parameters: a step advances all of them.
    state.learner_steps = steps_;
    state.learner_rng = rng_.state();
    // Async: a fault of the learner or of an actor drained before is raised by now;
    // it ends the run instead of a checkpoint of what it may have left half done.
    if (failure.raised()) failure.rethrow();
    // Never a non-finite parameter on disk: a run resumed from it would be lost. (A
    // step that made one has ended the run already; this is the last guard.)
    if (const std::string why = non_finite_step({}, policy_->parameters(), target_policy_->parameters()); !why.empty())
      throw PluginFault("checkpoint at env step " + std::to_string(state.env_steps) + " not written: optimizer plugin '" +
                        plugin_ + "' " + why);
    state.policy = serialized(policy_->parameters());
    state.target_policy = serialized(target_policy_->parameters());
    std::ostringstream optimizer;
    optimizer_->save(optimizer);
    state.optimizer = optimizer.str();
    normalization_.save(state);
  }
  std::lock_guard lock(metrics_mutex_);
  state.metric_sums.assign(metric_sums_.begin(), metric_sums_.end());
  state.metric_count = metric_count_;
}

void Learner::restore(const CheckpointState& state) {
  steps_ = state.learner_steps;
  rng_.set_state(state.learner_rng);
  load_checkpoint_parameters(policy_->parameters(), state.policy, "policy");
  load_checkpoint_parameters(target_policy_->parameters(), state.target_policy, "target policy");
  std::istringstream optimizer(state.optimizer);
  try {
    optimizer_->load(optimizer);
  } catch (const std::exception& e) {
    throw CheckpointError(std::string("the checkpoint's optimizer state does not fit this experiment: ") + e.what());
  }
  metric_sums_ = std::map<std::string, double>(state.metric_sums.begin(), state.metric_sums.end());
  metric_count_ = state.metric_count;
}

}  // namespace ho2
