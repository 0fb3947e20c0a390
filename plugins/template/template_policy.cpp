#include "template_policy.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "ho2/ad/ops.hpp"
#include "ho2/rng.hpp"

namespace ho2 {

namespace {

// The initial weights come from the factory's seed only, so two heads made with one
// seed compute the same function.
MultiHeadLinear make_mean(ParameterSet& params, const EnvSpec& env, std::uint64_t seed) {
  Rng rng(seed);
  return MultiHeadLinear(params, "mean", env.observation_size, env.action_size, std::max(1, env.num_tasks()), rng);
}

}  // namespace

TemplatePolicy::TemplatePolicy(const Settings& settings, const EnvSpec& env, std::uint64_t seed)
    : observation_size_(env.observation_size),
      action_size_(env.action_size),
      mean_(make_mean(params_, env, seed)),
      log_stddev_(params_.add("log_stddev", 1, env.action_size)) {
  log_stddev_.value.setConstant(static_cast<float>(std::log(settings.get_float("init_stddev"))));
}

PolicyOutput TemplatePolicy::forward(Tape& tape, const Matrix& observation, std::span<const int> task) {
  if (observation.cols() != observation_size_)
    throw std::invalid_argument("template_policy: observation has " + std::to_string(observation.cols()) +
                                " columns, expected " + std::to_string(observation_size_));
  if (task.size() != static_cast<std::size_t>(observation.rows()))
    throw std::invalid_argument("template_policy: one task index per observation row is needed");
  const Var x = tape.constant(observation);
  PolicyOutput out;
  out.num_options = 1;
  out.action_size = action_size_;
  out.mean = mean_(x, task);
  // exp of a 1 x A parameter, broadcast to every row by adding an N x A zero block.
  const Var zeros = tape.constant_expr(Matrix::Zero(observation.rows(), action_size_));
  out.stddev = zeros + exp(tape.param(log_stddev_));
  return out;
}

}  // namespace ho2
