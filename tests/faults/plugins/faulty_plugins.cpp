// Misbehaving plugins for test_faults, in a folder of their own (never build/plugins/,
// so discovery of the real plugins is unaffected): a simulator that throws, hangs or
// returns non-finite values at a chosen step, and an optimizer whose loss or
// parameters turn NaN, that throws or hangs. Standalone, as every plugin is.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <istream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../../support/line_world.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/register.hpp"
#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

[[noreturn]] void hang() {
  for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
}

// A point on a line; the action moves it, the reward is -|x|. The fault happens at
// every `fault_every`-th step of the instance (counted over its episodes; resets for
// nan_reset), so the evaluator's instance and each actor's count on their own.
class FaultySimulator final : public ho2::Simulator {
 public:
  explicit FaultySimulator(const ho2::Settings& s)
      : spec_(ho2_test::line_world_spec(static_cast<int>(s.get_int("max_episode_steps")))), fault_(s.get_string("fault")),
        every_(s.get_int("fault_every")), delay_(std::chrono::duration<double>(s.get_float("step_seconds"))) {}
  const ho2::EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed, int, std::span<float> obs) override {
    const float x = world_.reset(seed);
    obs[0] = fault_ == "nan_reset" && ++resets_ % every_ == 0 ? kNaN : x;
  }
  ho2::StepResult step(std::span<const float> a, std::span<float> obs, std::span<float> rewards) override {
    if (delay_.count() > 0) std::this_thread::sleep_for(delay_);
    const bool fault = ++steps_ % every_ == 0;
    if (fault && fault_ == "throw")
      throw std::runtime_error("faulty: injected failure at step " + std::to_string(steps_) + " of this instance");
    if (fault && fault_ == "hang") hang();
    ho2::StepResult r;
    r.truncated = world_.move(a[0], spec_.max_episode_steps);
    obs[0] = fault && fault_ == "nan_observation" ? kNaN : world_.x;
    rewards[0] = fault && fault_ == "nan_reward" ? kNaN : world_.reward();
    return r;
  }

 private:
  ho2::EnvSpec spec_;
  std::string fault_;
  std::int64_t every_;
  std::chrono::duration<double> delay_;
  std::int64_t steps_ = 0, resets_ = 0;
  ho2_test::LineWorld world_;
};

constexpr ho2::SettingSpec kSimulatorSettings[] = {
    {"fault", ho2::SettingType::String, "\"none\"", 0, 0, "what goes wrong at every fault_every-th step",
     "none|throw|hang|nan_reward|nan_observation|nan_reset"},
    {"fault_every", ho2::SettingType::Int, "50", 1, 1e9, "steps (resets for nan_reset) of the instance between faults",
     nullptr},
    {"max_episode_steps", ho2::SettingType::Int, "10", 1, 1000, "episode length", nullptr},
    {"step_seconds", ho2::SettingType::Float, "0", 0, 1, "wall time every step sleeps (a slow simulator)", nullptr},
};

// Weight decay on the policy (a change every step, always finite) until its step
// `fault_step`, where the fault happens: a NaN loss, a NaN parameter, a throw, a hang.
class FaultyOptimizer final : public ho2::Optimizer {
 public:
  FaultyOptimizer(const ho2::Settings& s, const ho2::OptimizerContext& context)
      : context_(context), fault_(s.get_string("fault")), fault_step_(s.get_int("fault_step")) {}
  std::vector<ho2::MetricInfo> metric_info() const override { return {{"loss", "sum of the squared parameters"}}; }
  ho2::Metrics step(const ho2::SegmentBatch&) override {
    ho2::ParameterSet& params = context_.policy->parameters();
    const bool fault = ++steps_ >= fault_step_;
    if (fault && fault_ == "throw") throw std::runtime_error("faulty_optimizer: injected failure");
    if (fault && fault_ == "hang") hang();
    double loss = 0;
    for (auto& p : params) {
      p.value *= 0.999f;
      loss += p.value.squaredNorm();
    }
    if (fault && fault_ == "nan_parameter") params[0].value(0, 0) = kNaN;
    context_.target_policy->parameters().copy_from(params);
    return {{"loss", fault && fault_ == "nan_loss" ? std::nan("") : loss}};
  }
  void save(std::ostream& out) const override { out << steps_ << ' '; }
  void load(std::istream& in) override { in >> steps_; }

 private:
  ho2::OptimizerContext context_;
  std::string fault_;
  std::int64_t fault_step_;
  std::int64_t steps_ = 0;
};

constexpr ho2::SettingSpec kOptimizerSettings[] = {
    {"fault", ho2::SettingType::String, "\"none\"", 0, 0, "what goes wrong from step fault_step on",
     "none|throw|hang|nan_loss|nan_parameter"},
    {"fault_step", ho2::SettingType::Int, "10", 1, 1e9, "the first learner step that goes wrong", nullptr},
};

}  // namespace

HO2_REGISTER_SIMULATOR(faulty, FaultySimulator, "1.0.0", "Test: throws, hangs or returns NaN at chosen steps",
                       kSimulatorSettings)
HO2_REGISTER_OPTIMIZER(faulty_optimizer, FaultyOptimizer, "1.0.0",
                       "Test: weight decay whose loss or parameters turn NaN, or that throws or hangs", kOptimizerSettings)
HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, faulty), HO2_DESCRIPTOR(optimizer, faulty_optimizer))
