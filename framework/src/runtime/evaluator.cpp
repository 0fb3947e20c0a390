#include "ho2/runtime/evaluator.hpp"

#include <cstdint>
#include <numeric>
#include <string>

#include "faults.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/sim/action.hpp"

namespace ho2 {

double EvalResult::mean_return() const {
  return return_mean.empty() ? 0.0
                             : std::accumulate(return_mean.begin(), return_mean.end(), 0.0) /
                                   static_cast<double>(return_mean.size());
}

double EvalResult::mean_success() const {
  return success_rate.empty() ? 0.0
                              : std::accumulate(success_rate.begin(), success_rate.end(), 0.0) /
                                    static_cast<double>(success_rate.size());
}

Evaluator::Evaluator(const Experiment& experiment, int episodes_per_task, bool use_mean)
    : experiment_(experiment), episodes_(episodes_per_task), use_mean_(use_mean), sim_(experiment.make_simulator()),
      policy_(experiment) {}

EvalResult Evaluator::run(std::int64_t env_steps, const EvalObserver& observer) {
  const EnvSpec& env = experiment_.env();
  std::vector<float> obs(static_cast<std::size_t>(env.observation_size)), action(static_cast<std::size_t>(env.action_size)),
      rewards(static_cast<std::size_t>(env.num_tasks()));
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(env.image_bytes));
  const std::string& simulator = experiment_.config().simulator.plugin;
  EvalResult result;
  result.env_steps = env_steps;
  // The same evaluation episodes every time: seeds depend on the experiment only.
  Rng seeds = Rng(experiment_.seed()).split(0xe7a1);
  for (int task = 0; task < env.num_tasks(); ++task) {
    double returns = 0, successes = 0;
    for (int e = 0; e < episodes_; ++e) {
      Rng rng(seeds.next());
      const auto where = [&](int t) {
        return "the evaluation at env step " + std::to_string(env_steps) + " (task '" +
               env.task_names[static_cast<std::size_t>(task)] + "', episode " + std::to_string(e) + ", step " +
               std::to_string(t) + ")";
      };
      try {
        sim_->reset(rng.next(), task, obs);
        if (!pixels.empty()) sim_->observe_images(pixels);
      } catch (const std::exception& error) {
        throw plugin_threw(where(0), "simulator", simulator, "reset", error);
      }
      OptionState state;
      bool success = false;
      double ret = 0;
      // A non-finite observation or reward (a blow-up the simulator did not report)
      // ends the episode; its return is that of the steps before.
      for (int t = 0; t < env.max_episode_steps && all_finite(obs); ++t) {
        const int option = policy_.act({obs, pixels}, task, state, rng, use_mean_, action).option;
        if (observer) observer({task, e, t, option, obs, action, ret, sim_.get()});
        StepResult r;
        try {
          r = sim_->step(action, obs, rewards);
          if (!pixels.empty()) sim_->observe_images(pixels);
        } catch (const std::exception& error) {
          throw plugin_threw(where(t), "simulator", simulator, "step", error);
        }
        if (!all_finite(obs) || !all_finite(rewards)) break;
        ret += rewards[static_cast<std::size_t>(task)];
        success = success || r.success;
        if (r.terminated || r.truncated) break;
      }
      returns += ret;
      successes += success ? 1 : 0;
    }
    result.return_mean.push_back(returns / episodes_);
    result.success_rate.push_back(successes / episodes_);
  }
  return result;
}

}  // namespace ho2
