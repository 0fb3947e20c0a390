// Tests of the Simulator conformance suite itself: it passes on pointmass and fails,
// at the right check, on small simulators that each break one promise, so the
// suite cannot pass vacuously.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "ho2/conformance.hpp"
#include "ho2/plugin_ptr.hpp"
#include "ho2/rng.hpp"
#include "ho2/sim/action.hpp"
#include "ho2/simulator.hpp"
#include "pointmass.hpp"

namespace {

// What a broken simulator gets wrong; kNone is a correct reference simulator.
enum class Flaw {
  kNone,
  kNondeterministic,     // reset ignores the seed and draws from a global counter
  kIgnoresSeed,          // every seed gives the same episode
  kNanObservation,       // one observation entry becomes NaN
  kNoClipping,           // uses the raw action
  kShortRewards,         // writes one reward fewer than num_tasks
  kLongRewards,          // writes one reward more than num_tasks
  kAcceptsWrongSize,     // reads the action without checking its size
  kWrongException,       // rejects a wrong size with std::runtime_error
  kTerminatesAndTruncates,  // reports both flags at the time limit
  kNeverTruncates,       // ignores the time limit
  kLeaksState,           // reset keeps the velocity of the previous episode
  kInfiniteReward,       // huge actions overflow the reward to inf
  kGapInGroups,          // groups do not cover the observation
  kInvertedBounds,       // action_low > action_high
};

// A 1-D damped mass on a line, 2 tasks (reach +0.5 or -0.5), each flaw a small change.
class Toy final : public ho2::Simulator {
 public:
  explicit Toy(Flaw flaw) : flaw_(flaw) {
    spec_.groups = {{"proprio", 0, 2}, {"task", 2, 2}};
    spec_.observation_size = 4;
    if (flaw_ == Flaw::kGapInGroups) spec_.groups[1].offset = 3;
    spec_.action_size = 1;
    spec_.action_low = {-1.0f};
    spec_.action_high = {1.0f};
    if (flaw_ == Flaw::kInvertedBounds) std::swap(spec_.action_low, spec_.action_high);
    spec_.task_names = {"right", "left"};
    spec_.max_episode_steps = 40;
    spec_.control_dt = 0.1;
  }

  const ho2::EnvSpec& spec() const override { return spec_; }

  void reset(std::uint64_t seed, int task, std::span<float> obs) override {
    static std::uint64_t global_counter = 0;
    const std::uint64_t s = flaw_ == Flaw::kNondeterministic ? ++global_counter
                            : flaw_ == Flaw::kIgnoresSeed    ? 0
                                                             : seed;
    ho2::Rng rng(s);
    x_ = 0.3 * (2.0 * rng.uniform() - 1.0);
    if (flaw_ != Flaw::kLeaksState) v_ = 0.0;
    task_ = task;
    steps_ = 0;
    write(obs);
  }

  ho2::StepResult step(std::span<const float> action, std::span<float> obs, std::span<float> rewards) override {
    float a = 0.0f;
    if (flaw_ == Flaw::kAcceptsWrongSize) {
      a = action.empty() ? 0.0f : std::clamp(action[0], -1.0f, 1.0f);
    } else if (flaw_ == Flaw::kWrongException) {
      if (action.size() != 1) throw std::runtime_error("bad action size");
      a = std::clamp(action[0], -1.0f, 1.0f);
    } else if (flaw_ == Flaw::kNoClipping) {
      if (action.size() != 1) throw std::invalid_argument("bad action size");
      a = std::clamp(action[0], -2.0f, 2.0f);  // the wrong bounds
    } else {
      float clipped[1];
      ho2::clip_action(action, spec_.action_low, spec_.action_high, clipped);
      a = clipped[0];
    }
    v_ = 0.8 * v_ + 0.2 * a;
    x_ = std::clamp(x_ + 0.1 * v_, -2.0, 2.0);
    ++steps_;
    const int n = spec_.num_tasks() + (flaw_ == Flaw::kShortRewards ? -1 : flaw_ == Flaw::kLongRewards ? 1 : 0);
    // kLongRewards writes past the span on purpose: the suite's canaries see it.
    for (int i = 0; i < n; ++i) rewards.data()[i] = std::abs(x_ - goal(i)) < 0.1 ? 1.0f : 0.0f;
    if (flaw_ == Flaw::kInfiniteReward && std::abs(action[0]) > 1e5f) rewards[0] = std::numeric_limits<float>::infinity();
    ho2::StepResult r;
    r.success = std::abs(x_ - goal(task_)) < 0.1;
    r.terminated = r.success;
    const bool at_limit = steps_ >= spec_.max_episode_steps && flaw_ != Flaw::kNeverTruncates;
    r.truncated = at_limit && (!r.terminated || flaw_ == Flaw::kTerminatesAndTruncates);
    if (flaw_ == Flaw::kTerminatesAndTruncates && at_limit) r.terminated = true;
    write(obs);
    return r;
  }

 private:
  static double goal(int task) { return task == 0 ? 0.5 : -0.5; }

  void write(std::span<float> obs) const {
    obs[0] = static_cast<float>(x_);
    obs[1] = flaw_ == Flaw::kNanObservation && steps_ > 3 ? std::nanf("") : static_cast<float>(v_);
    obs[2] = task_ == 0 ? 1.0f : 0.0f;
    obs[3] = task_ == 1 ? 1.0f : 0.0f;
  }

  Flaw flaw_;
  ho2::EnvSpec spec_;
  double x_ = 0.0, v_ = 0.0;
  int task_ = 0, steps_ = 0;
};

ho2::SimulatorConformanceOptions quick_options() {
  ho2::SimulatorConformanceOptions o;
  o.random_steps = 2000;
  return o;
}

ho2::ConformanceReport check_toy(Flaw flaw) {
  return ho2::check_simulator([flaw] { return ho2::make_local<ho2::Simulator>(new Toy(flaw)); }, quick_options());
}

const ho2::ConformanceCheck* find(const ho2::ConformanceReport& report, const std::string& name) {
  for (const auto& c : report.checks)
    if (c.name == name) return &c;
  return nullptr;
}

std::string summary(const ho2::ConformanceReport& report) {
  std::string s;
  for (const auto& c : report.checks) s += (c.passed ? "  pass " : "  FAIL ") + c.name + ": " + c.detail + "\n";
  return s;
}

// The flaw must fail exactly the checks `expected` (those whose promise it breaks,
// directly or through what they measure), and the report as a whole.
void expect_failures(Flaw flaw, const std::set<std::string>& expected) {
  const auto report = check_toy(flaw);
  INFO(summary(report));
  std::set<std::string> failed;
  for (const auto& c : report.checks)
    if (!c.passed) failed.insert(c.name);
  CHECK(failed == expected);
  CHECK_FALSE(report.passed());
}

}  // namespace

TEST_CASE("suite passes on pointmass with every check run") {
  ho2::SimulatorConformanceOptions options;
  options.subject = "simulator pointmass";
  const auto report = ho2::check_simulator(
      [] { return ho2::make_local<ho2::Simulator>(new ho2::PointMass(ho2::PointMassConfig{})); }, options);
  INFO(summary(report));
  CHECK(report.passed());
  CHECK(report.subject == "simulator pointmass");
  for (const char* name : {"construct", "spec_consistency", "reset_finite", "determinism", "reward_vector_length",
                           "clipping", "wrong_size_action", "termination_semantics", "finite_under_extreme_actions",
                           "reset_after_termination"})
    CHECK_MESSAGE(find(report, name) != nullptr, name);
  MESSAGE(summary(report));
}

TEST_CASE("suite passes on the correct toy simulator") {
  const auto report = check_toy(Flaw::kNone);
  INFO(summary(report));
  CHECK(report.passed());
}

TEST_CASE("suite catches each broken promise at the right check") {
  SUBCASE("nondeterministic reset") {
    expect_failures(Flaw::kNondeterministic,
                    {"determinism", "clipping", "wrong_size_action", "reset_after_termination"});
  }
  SUBCASE("seed ignored") { expect_failures(Flaw::kIgnoresSeed, {"determinism"}); }
  SUBCASE("NaN observation") { expect_failures(Flaw::kNanObservation, {"finite_under_extreme_actions"}); }
  SUBCASE("no clipping") { expect_failures(Flaw::kNoClipping, {"clipping"}); }
  SUBCASE("reward vector too short") {
    expect_failures(Flaw::kShortRewards, {"reward_vector_length", "finite_under_extreme_actions"});
  }
  SUBCASE("reward vector too long") { expect_failures(Flaw::kLongRewards, {"reward_vector_length"}); }
  SUBCASE("wrong-size action accepted") { expect_failures(Flaw::kAcceptsWrongSize, {"wrong_size_action"}); }
  SUBCASE("wrong exception type") { expect_failures(Flaw::kWrongException, {"wrong_size_action"}); }
  SUBCASE("terminated and truncated together") {
    expect_failures(Flaw::kTerminatesAndTruncates, {"termination_semantics", "finite_under_extreme_actions"});
  }
  SUBCASE("time limit ignored") {
    expect_failures(Flaw::kNeverTruncates, {"termination_semantics", "reset_after_termination"});
  }
  SUBCASE("state leaks across resets") {
    expect_failures(Flaw::kLeaksState, {"determinism", "reset_after_termination"});
  }
  SUBCASE("infinite reward under huge actions") {
    expect_failures(Flaw::kInfiniteReward, {"clipping", "finite_under_extreme_actions"});
  }
  SUBCASE("groups leave a gap") { expect_failures(Flaw::kGapInGroups, {"spec_consistency", "remaining_checks"}); }
  SUBCASE("inverted action bounds") {
    expect_failures(Flaw::kInvertedBounds, {"spec_consistency", "remaining_checks"});
  }
}

TEST_CASE("suite reports a throwing factory and a null factory as failures") {
  const auto throwing = ho2::check_simulator(
      []() -> ho2::PluginPtr<ho2::Simulator> { throw std::runtime_error("no model file"); }, quick_options());
  REQUIRE(throwing.checks.size() == 1);
  CHECK(throwing.checks[0].name == "construct");
  CHECK_FALSE(throwing.passed());
  CHECK(throwing.checks[0].detail.find("no model file") != std::string::npos);

  const auto null = ho2::check_simulator([] { return ho2::PluginPtr<ho2::Simulator>(); }, quick_options());
  CHECK_FALSE(null.passed());
}
