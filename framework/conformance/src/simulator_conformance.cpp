// The Simulator conformance suite (declared in ho2/conformance.hpp): one named
// check per promise of the Simulator contract (ho2/simulator.hpp). Every check
// works on fresh instances from the factory, so one broken promise does not hide
// or cause another, and every exception becomes a failed check with its message.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ho2/conformance.hpp"
#include "ho2/env_spec.hpp"
#include "ho2/rng.hpp"
#include "ho2/simulator.hpp"

namespace ho2 {
namespace {

using SimulatorPtr = PluginPtr<Simulator>;
using SimulatorMaker = std::function<SimulatorPtr()>;

// A check's failure; its message becomes the check's detail.
class CheckFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& why) { throw CheckFailed(why); }

template <class Body>
void run_check(ConformanceReport& report, const char* name, Body&& body) {
  ConformanceCheck check{name, false, ""};
  try {
    check.detail = body();
    check.passed = true;
  } catch (const CheckFailed& e) {
    check.detail = e.what();
  } catch (const std::exception& e) {
    check.detail = std::string("unexpected exception: ") + e.what();
  } catch (...) {
    check.detail = "unexpected exception of a non-standard type";
  }
  report.checks.push_back(std::move(check));
}

SimulatorPtr make_simulator(const SimulatorMaker& make) {
  SimulatorPtr sim = make();
  if (!sim) fail("the factory returned no simulator");
  return sim;
}

// A float buffer with canaries on both sides and a NaN fill, so a check can tell
// whether the simulator wrote every entry it owes and none beyond.
class GuardedBuffer {
 public:
  explicit GuardedBuffer(int size) : size_(size), storage_(static_cast<std::size_t>(size) + 2 * kGuard) {}

  std::span<float> prepare() {
    std::fill(storage_.begin(), storage_.begin() + kGuard, kCanary);
    std::fill(storage_.end() - kGuard, storage_.end(), kCanary);
    auto inner = span();
    std::fill(inner.begin(), inner.end(), std::numeric_limits<float>::quiet_NaN());
    return inner;
  }
  std::span<float> span() { return std::span(storage_).subspan(kGuard, static_cast<std::size_t>(size_)); }
  std::span<const float> values() const {
    return std::span(storage_).subspan(kGuard, static_cast<std::size_t>(size_));
  }
  bool guards_intact() const {
    auto is_canary = [](float v) { return std::memcmp(&v, &kCanary, sizeof v) == 0; };
    return std::all_of(storage_.begin(), storage_.begin() + kGuard, is_canary) &&
           std::all_of(storage_.end() - kGuard, storage_.end(), is_canary);
  }
  // Index of the first non-finite entry (never written, or NaN/inf), or -1.
  int first_non_finite() const {
    auto v = values();
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i])) return static_cast<int>(i);
    return -1;
  }

 private:
  static constexpr std::size_t kGuard = 8;
  static constexpr float kCanary = 1.234567e-13f;
  int size_;
  std::vector<float> storage_;
};

// One simulator with its buffers and a recorded trajectory (observations and
// rewards of every call, concatenated) for bit-wise comparison.
struct Runner {
  Runner(const SimulatorMaker& make, const EnvSpec& spec)
      : sim(make_simulator(make)), obs(spec.observation_size), rewards(spec.num_tasks()),
        pixels(static_cast<std::size_t>(spec.image_bytes)) {}

  void reset(std::uint64_t seed, int task) {
    sim->reset(seed, task, obs.prepare());
    record(false);
  }
  StepResult step(std::span<const float> action) {
    const StepResult r = sim->step(action, obs.prepare(), rewards.prepare());
    record(true);
    return r;
  }
  // Camera images join the trace (one float per byte), so every bit-wise comparison
  // of two runs compares their images too.
  void record(bool with_rewards) {
    auto o = obs.values();
    trace.insert(trace.end(), o.begin(), o.end());
    if (!pixels.empty()) {
      sim->observe_images(pixels);
      trace.insert(trace.end(), pixels.begin(), pixels.end());
    }
    if (with_rewards) {
      auto r = rewards.values();
      trace.insert(trace.end(), r.begin(), r.end());
    }
  }

  SimulatorPtr sim;
  GuardedBuffer obs;
  GuardedBuffer rewards;
  std::vector<std::uint8_t> pixels;
  std::vector<float> trace;
};

bool same_bits(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

bool same_flags(const StepResult& a, const StepResult& b) {
  return a.terminated == b.terminated && a.truncated == b.truncated && a.blew_up == b.blew_up &&
         a.success == b.success;
}

std::string describe(const StepResult& r) {
  std::ostringstream s;
  s << "{terminated=" << r.terminated << ", truncated=" << r.truncated << ", blew_up=" << r.blew_up
    << ", success=" << r.success << "}";
  return s.str();
}

// Uniform in [low, high].
void random_action(Rng& rng, const EnvSpec& spec, std::span<float> out) {
  for (int i = 0; i < spec.action_size; ++i)
    out[i] = static_cast<float>(spec.action_low[i] + rng.uniform() * (spec.action_high[i] - spec.action_low[i]));
}

// Uniform in the bounds scaled 10x about their centre, with one component in ten
// replaced by +-1e6.
void extreme_action(Rng& rng, const EnvSpec& spec, std::span<float> out) {
  for (int i = 0; i < spec.action_size; ++i) {
    const double centre = 0.5 * (spec.action_low[i] + spec.action_high[i]);
    const double half = 0.5 * (spec.action_high[i] - spec.action_low[i]);
    const double u = rng.uniform();
    if (u < 0.05)
      out[i] = -1e6f;
    else if (u < 0.1)
      out[i] = 1e6f;
    else
      out[i] = static_cast<float>(centre + 10.0 * half * (2.0 * rng.uniform() - 1.0));
  }
}

std::uint64_t episode_seed(const SimulatorConformanceOptions& options, int episode) {
  return options.seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(episode + 1);
}

bool same_spec(const EnvSpec& a, const EnvSpec& b) {
  if (a.groups.size() != b.groups.size() || a.images.size() != b.images.size()) return false;
  for (std::size_t i = 0; i < a.images.size(); ++i)
    if (a.images[i].name != b.images[i].name || a.images[i].bytes() != b.images[i].bytes() ||
        a.images[i].offset != b.images[i].offset)
      return false;
  for (std::size_t i = 0; i < a.groups.size(); ++i)
    if (a.groups[i].name != b.groups[i].name || a.groups[i].offset != b.groups[i].offset ||
        a.groups[i].size != b.groups[i].size)
      return false;
  return a.observation_size == b.observation_size && a.action_size == b.action_size &&
         a.action_low == b.action_low && a.action_high == b.action_high && a.task_names == b.task_names &&
         a.max_episode_steps == b.max_episode_steps && a.control_dt == b.control_dt;
}

// Image groups: named apart from the float groups, contiguous in the pixel buffer,
// placed after the float observation in a network's input row.
void check_image_groups(const EnvSpec& spec, std::set<std::string>& names, std::ostringstream& summary) {
  int next = 0;
  for (const auto& g : spec.images) {
    if (g.name.empty()) fail("an image group has no name");
    if (!names.insert(g.name).second) fail("group name '" + g.name + "' appears twice");
    if (g.height <= 0 || g.width <= 0 || g.channels <= 0)
      fail("image '" + g.name + "' is " + std::to_string(g.height) + "x" + std::to_string(g.width) + "x" +
           std::to_string(g.channels));
    if (g.offset != next || g.input_offset != spec.observation_size + next)
      fail("image '" + g.name + "' starts at byte " + std::to_string(g.offset) + " (input column " +
           std::to_string(g.input_offset) + "), expected " + std::to_string(next) + " (" +
           std::to_string(spec.observation_size + next) + "): images must be contiguous and in order");
    next += g.bytes();
    summary << ", image " << g.name << " " << g.height << "x" << g.width << "x" << g.channels;
  }
  if (next != spec.image_bytes)
    fail("images cover " + std::to_string(next) + " bytes, image_bytes is " + std::to_string(spec.image_bytes));
}

std::string check_spec_consistency(const SimulatorMaker& make, const EnvSpec& spec) {
  std::ostringstream summary;
  if (spec.observation_size <= 0) fail("observation_size must be positive");
  if (spec.groups.empty()) fail("no observation groups");
  int next = 0;
  std::set<std::string> names;
  summary << "observation " << spec.observation_size << " (";
  for (const auto& g : spec.groups) {
    if (g.name.empty()) fail("an observation group has no name");
    if (!names.insert(g.name).second) fail("observation group '" + g.name + "' appears twice");
    if (g.size <= 0) fail("observation group '" + g.name + "' has size " + std::to_string(g.size));
    if (g.offset != next)
      fail("observation group '" + g.name + "' starts at " + std::to_string(g.offset) + ", expected " +
           std::to_string(next) + " (groups must be contiguous and in order)");
    next += g.size;
    summary << (g.offset == 0 ? "" : ", ") << g.name << " " << g.size;
  }
  if (next != spec.observation_size)
    fail("groups cover " + std::to_string(next) + " columns, observation_size is " +
         std::to_string(spec.observation_size));
  check_image_groups(spec, names, summary);
  if (spec.action_size <= 0) fail("action_size must be positive");
  if (spec.action_low.size() != static_cast<std::size_t>(spec.action_size) ||
      spec.action_high.size() != static_cast<std::size_t>(spec.action_size))
    fail("action bounds have " + std::to_string(spec.action_low.size()) + " / " +
         std::to_string(spec.action_high.size()) + " entries, action_size is " + std::to_string(spec.action_size));
  for (int i = 0; i < spec.action_size; ++i)
    if (!std::isfinite(spec.action_low[i]) || !std::isfinite(spec.action_high[i]) ||
        !(spec.action_low[i] < spec.action_high[i]))
      fail("action bound " + std::to_string(i) + " is [" + std::to_string(spec.action_low[i]) + ", " +
           std::to_string(spec.action_high[i]) + "]: need finite low < high");
  if (spec.num_tasks() < 1) fail("no tasks: num_tasks must be at least 1");
  for (const auto& t : spec.task_names)
    if (t.empty()) fail("a task has an empty name");
  if (spec.max_episode_steps <= 0) fail("max_episode_steps must be positive");
  if (!(spec.control_dt > 0.0) || !std::isfinite(spec.control_dt)) fail("control_dt must be positive and finite");

  // The spec is fixed for the instance's lifetime: stepping must not change it.
  // (Guarded buffers: a simulator that writes too far is reported by its own check.)
  Runner run(make, spec);
  const EnvSpec before = run.sim->spec();
  if (!same_spec(before, spec)) fail("two instances from the same settings report different specs");
  std::vector<float> action(static_cast<std::size_t>(spec.action_size));
  for (int i = 0; i < spec.action_size; ++i) action[i] = 0.5f * (spec.action_low[i] + spec.action_high[i]);
  run.reset(1, 0);
  run.step(action);
  if (!same_spec(run.sim->spec(), before)) fail("spec() changed after reset and step");
  summary << "), action " << spec.action_size << ", " << spec.num_tasks() << " tasks, limit "
          << spec.max_episode_steps << " steps, dt " << spec.control_dt;
  return summary.str();
}

std::string check_reset_finite(const SimulatorMaker& make, const EnvSpec& spec,
                               const SimulatorConformanceOptions& options) {
  Runner run(make, spec);
  int resets = 0;
  for (int task = 0; task < spec.num_tasks(); ++task) {
    for (int k = 0; k < 4; ++k) {
      run.reset(episode_seed(options, k), task);
      ++resets;
      if (!run.obs.guards_intact()) fail("reset(task " + std::to_string(task) + ") wrote outside the observation");
      if (const int i = run.obs.first_non_finite(); i >= 0)
        fail("reset(task " + std::to_string(task) + ") left observation[" + std::to_string(i) +
             "] non-finite or unwritten (" + std::to_string(run.obs.values()[i]) + ")");
    }
  }
  return std::to_string(resets) + " resets over " + std::to_string(spec.num_tasks()) + " tasks";
}

// Runs `steps` steps of random in-bounds actions (resetting at episode ends) and
// returns the trajectory; `warm_up` first runs a few steps of another episode so
// state left over from an earlier episode would show.
std::vector<float> random_trajectory(const SimulatorMaker& make, const EnvSpec& spec, std::uint64_t seed,
                                     int steps, bool warm_up) {
  Runner run(make, spec);
  std::vector<float> action(static_cast<std::size_t>(spec.action_size));
  if (warm_up) {
    Rng other(seed ^ 0xABCDEFULL);
    run.reset(seed + 12345, spec.num_tasks() - 1);
    for (int t = 0; t < 7; ++t) {
      random_action(other, spec, action);
      const auto r = run.step(action);
      if (r.terminated || r.truncated) break;
    }
    run.trace.clear();
  }
  Rng rng(seed);
  int episode = 0;
  run.reset(seed, 0);
  std::vector<float> flags;
  for (int t = 0; t < steps; ++t) {
    random_action(rng, spec, action);
    const auto r = run.step(action);
    flags.push_back(static_cast<float>(r.terminated + 2 * r.truncated + 4 * r.blew_up + 8 * r.success));
    if (r.terminated || r.truncated) {
      ++episode;
      run.reset(seed + static_cast<std::uint64_t>(episode), episode % spec.num_tasks());
    }
  }
  run.trace.insert(run.trace.end(), flags.begin(), flags.end());
  return run.trace;
}

std::string check_determinism(const SimulatorMaker& make, const EnvSpec& spec,
                              const SimulatorConformanceOptions& options) {
  const int steps = options.determinism_steps;
  const auto a = random_trajectory(make, spec, options.seed, steps, false);
  const auto b = random_trajectory(make, spec, options.seed, steps, true);
  if (a.size() != b.size() || !same_bits(a, b)) {
    std::size_t i = 0;
    while (i < std::min(a.size(), b.size()) && std::memcmp(&a[i], &b[i], sizeof(float)) == 0) ++i;
    fail("same seed, task and actions gave different outputs (first difference at recorded value " +
         std::to_string(i) + "; the second instance had run another episode before)");
  }
  // Different seeds must give different episodes (randomized spawn, noise, ...).
  const int short_steps = std::min(steps, 20);
  for (std::uint64_t other = 1; other <= 4; ++other) {
    Runner x(make, spec), y(make, spec);
    x.reset(options.seed, 0);
    y.reset(options.seed + other, 0);
    std::vector<float> action(static_cast<std::size_t>(spec.action_size));
    Rng rng(options.seed);
    for (int t = 0; t < short_steps; ++t) {
      random_action(rng, spec, action);
      const auto rx = x.step(action);
      const auto ry = y.step(action);
      if (rx.terminated || rx.truncated || ry.terminated || ry.truncated) break;
    }
    if (!same_bits(x.trace, y.trace))
      return std::to_string(steps) + " steps bit-identical across two instances; seeds " +
             std::to_string(options.seed) + " and " + std::to_string(options.seed + other) + " differ";
  }
  fail("seeds " + std::to_string(options.seed) + " .. " + std::to_string(options.seed + 4) +
       " all gave the same episode under the same actions: reset ignores its seed");
}

std::string check_reward_vector(const SimulatorMaker& make, const EnvSpec& spec,
                                const SimulatorConformanceOptions& options) {
  Runner run(make, spec);
  Rng rng(options.seed);
  std::vector<float> action(static_cast<std::size_t>(spec.action_size));
  int episode = 0;
  run.reset(episode_seed(options, episode), 0);
  const int steps = std::min(options.determinism_steps, 200);
  for (int t = 0; t < steps; ++t) {
    random_action(rng, spec, action);
    const auto r = run.step(action);
    if (!run.rewards.guards_intact())
      fail("step " + std::to_string(t) + " wrote outside the " + std::to_string(spec.num_tasks()) +
           "-entry reward vector");
    if (const int i = run.rewards.first_non_finite(); i >= 0)
      fail("step " + std::to_string(t) + " left rewards[" + std::to_string(i) + "] of " +
           std::to_string(spec.num_tasks()) + " unwritten or non-finite");
    if (!run.obs.guards_intact()) fail("step " + std::to_string(t) + " wrote outside the observation");
    if (r.terminated || r.truncated) {
      ++episode;
      run.reset(episode_seed(options, episode), episode % spec.num_tasks());
    }
  }
  return "every step wrote exactly " + std::to_string(spec.num_tasks()) + " rewards over " + std::to_string(steps) +
         " steps";
}

std::string check_clipping(const SimulatorMaker& make, const EnvSpec& spec,
                           const SimulatorConformanceOptions& options) {
  Runner wild(make, spec), tame(make, spec);
  Rng rng(options.seed + 99);
  std::vector<float> out_of_bounds(static_cast<std::size_t>(spec.action_size));
  std::vector<float> clipped(out_of_bounds.size());
  const float inf = std::numeric_limits<float>::infinity();
  int episode = 0;
  wild.reset(episode_seed(options, episode), 0);
  tame.reset(episode_seed(options, episode), 0);
  const int steps = std::min(options.determinism_steps, 200);
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < spec.action_size; ++i) {
      const double width = spec.action_high[i] - spec.action_low[i];
      const double u = rng.uniform();
      const double beyond = (1.0 + 9.0 * rng.uniform()) * width;
      // Below, above, far outside, infinite, or inside the bounds.
      float v = static_cast<float>(spec.action_low[i] + rng.uniform() * width);
      if (u < 0.3) v = static_cast<float>(spec.action_low[i] - beyond);
      else if (u < 0.6) v = static_cast<float>(spec.action_high[i] + beyond);
      else if (u < 0.7) v = u < 0.65 ? -1e6f : 1e6f;
      else if (u < 0.8) v = u < 0.75 ? -inf : inf;
      out_of_bounds[i] = v;
      clipped[i] = std::clamp(v, spec.action_low[i], spec.action_high[i]);
    }
    const auto rw = wild.step(out_of_bounds);
    const auto rt = tame.step(clipped);
    if (!same_flags(rw, rt) || !same_bits(wild.trace, tame.trace))
      fail("at step " + std::to_string(t) + " an out-of-bounds action gave a different result than the same action "
           "clipped into the bounds (" + describe(rw) + " vs " + describe(rt) + ")");
    if (rw.terminated || rw.truncated) {
      ++episode;
      wild.reset(episode_seed(options, episode), episode % spec.num_tasks());
      tame.reset(episode_seed(options, episode), episode % spec.num_tasks());
    }
  }
  return std::to_string(steps) + " steps of out-of-bounds actions (incl. +-1e6, +-inf) matched their clipped copies";
}

std::string check_wrong_size_action(const SimulatorMaker& make, const EnvSpec& spec,
                                    const SimulatorConformanceOptions& options) {
  Runner run(make, spec), reference(make, spec);
  run.reset(options.seed, 0);
  reference.reset(options.seed, 0);
  std::vector<float> action(static_cast<std::size_t>(2 * spec.action_size + 3));
  for (int i = 0; i < spec.action_size; ++i) action[i] = 0.5f * (spec.action_low[i] + spec.action_high[i]);
  const std::size_t n = static_cast<std::size_t>(spec.action_size);
  const std::size_t sizes[] = {0, n - 1, n + 1, action.size()};
  for (std::size_t size : sizes) {
    try {
      run.step(std::span<const float>(action).first(size));
    } catch (const std::invalid_argument&) {
      continue;
    } catch (const std::exception& e) {
      fail("an action of " + std::to_string(size) + " floats (action_size " + std::to_string(n) +
           ") threw something other than std::invalid_argument: " + e.what());
    }
    fail("an action of " + std::to_string(size) + " floats (action_size " + std::to_string(n) + ") was accepted");
  }
  // A rejected call must leave the episode untouched.
  run.trace.clear();
  reference.trace.clear();
  const auto a = run.step(std::span<const float>(action).first(n));
  const auto b = reference.step(std::span<const float>(action).first(n));
  if (!same_flags(a, b) || !same_bits(run.trace, reference.trace))
    fail("after the rejected actions, a correct step differs from an instance that never saw them");
  return "sizes 0, n-1, n+1, 2n+3 threw std::invalid_argument and left the episode unchanged";
}

std::string check_termination_semantics(const SimulatorMaker& make, const EnvSpec& spec,
                                        const SimulatorConformanceOptions& options) {
  Runner run(make, spec);
  Rng rng(options.seed + 7);
  std::vector<float> action(static_cast<std::size_t>(spec.action_size));
  int terminated = 0, at_limit = 0, blew_up = 0;
  const int tasks = std::min(spec.num_tasks(), 8);
  const int episodes = 2 * tasks;
  for (int e = 0; e < episodes; ++e) {
    const int task = e % tasks;
    const bool hold_still = e < tasks;  // the bounds' midpoint: the likeliest to reach the time limit
    run.reset(episode_seed(options, e), task);
    for (int t = 1;; ++t) {
      if (hold_still)
        for (int i = 0; i < spec.action_size; ++i) action[i] = 0.5f * (spec.action_low[i] + spec.action_high[i]);
      else
        random_action(rng, spec, action);
      const auto r = run.step(action);
      const std::string where = "episode " + std::to_string(e) + " (task " + std::to_string(task) + "), step " +
                                std::to_string(t) + ": " + describe(r);
      if (r.terminated && r.truncated) fail(where + ": terminated and truncated together");
      if (r.blew_up && !r.truncated) fail(where + ": blew_up without truncated");
      if (r.truncated && !r.blew_up && t != spec.max_episode_steps)
        fail(where + ": truncated before the time limit of " + std::to_string(spec.max_episode_steps) +
             " steps without a blow-up");
      if (!r.terminated && !r.truncated && t >= spec.max_episode_steps)
        fail(where + ": still running at the time limit of " + std::to_string(spec.max_episode_steps) + " steps");
      if (r.terminated) ++terminated;
      if (r.truncated && !r.blew_up) ++at_limit;
      if (r.blew_up) ++blew_up;
      if (r.terminated || r.truncated) break;
    }
  }
  return std::to_string(episodes) + " episodes: " + std::to_string(terminated) + " terminated, " +
         std::to_string(at_limit) + " truncated at the limit, " + std::to_string(blew_up) + " blew up";
}

std::string check_finite_under_extreme_actions(const SimulatorMaker& make, const EnvSpec& spec,
                                               const SimulatorConformanceOptions& options) {
  Runner run(make, spec);
  Rng rng(options.seed + 13);
  std::vector<float> action(static_cast<std::size_t>(spec.action_size));
  int episode = 0, blew_up = 0;
  run.reset(episode_seed(options, episode), 0);
  for (int t = 0; t < options.random_steps; ++t) {
    extreme_action(rng, spec, action);
    run.trace.clear();
    const auto r = run.step(action);
    if (const int i = run.obs.first_non_finite(); i >= 0)
      fail("step " + std::to_string(t) + " (episode " + std::to_string(episode) + "): observation[" +
           std::to_string(i) + "] = " + std::to_string(run.obs.values()[i]) + " " + describe(r));
    if (const int i = run.rewards.first_non_finite(); i >= 0)
      fail("step " + std::to_string(t) + " (episode " + std::to_string(episode) + "): rewards[" +
           std::to_string(i) + "] = " + std::to_string(run.rewards.values()[i]) + " " + describe(r));
    if (r.terminated && r.truncated) fail("step " + std::to_string(t) + ": terminated and truncated together");
    if (r.blew_up) ++blew_up;
    if (r.terminated || r.truncated) {
      ++episode;
      run.reset(episode_seed(options, episode), episode % spec.num_tasks());
      if (const int i = run.obs.first_non_finite(); i >= 0)
        fail("reset after step " + std::to_string(t) + ": observation[" + std::to_string(i) + "] not finite");
    }
  }
  return std::to_string(options.random_steps) + " steps, " + std::to_string(episode) + " episodes ended, " +
         std::to_string(blew_up) + " blow-ups (truncated)";
}

std::string check_reset_after_termination(const SimulatorMaker& make, const EnvSpec& spec,
                                          const SimulatorConformanceOptions& options) {
  Runner used(make, spec);
  Rng rng(options.seed + 21);
  std::vector<float> action(static_cast<std::size_t>(spec.action_size));
  // Play random episodes until one terminates (or the step budget is spent; then
  // the last episode end, a truncation, is used).
  const long budget = std::max<long>(options.random_steps, 20L * spec.max_episode_steps);
  bool saw_termination = false;
  long steps = 0;
  for (int episode = 0; !saw_termination && steps < budget; ++episode) {
    used.reset(episode_seed(options, 1000 + episode), episode % spec.num_tasks());
    for (int t = 1;; ++t) {
      random_action(rng, spec, action);
      const auto r = used.step(action);
      ++steps;
      saw_termination = r.terminated;
      if (r.terminated || r.truncated) break;
      if (t >= spec.max_episode_steps) fail("an episode did not end at the time limit");
    }
  }
  // The reset must match a fresh instance's reset, and so must the episode that
  // follows: first after the end of an episode, then in the middle of one.
  auto compare_after_reset = [&](const char* situation) {
    Runner fresh(make, spec);
    const int task = spec.num_tasks() - 1;
    used.trace.clear();
    used.reset(options.seed + 3, task);
    fresh.reset(options.seed + 3, task);
    Rng actions(options.seed + 5);
    for (int t = 0; t < 30; ++t) {
      random_action(actions, spec, action);
      const auto a = used.step(action);
      const auto b = fresh.step(action);
      if (!same_flags(a, b) || !same_bits(used.trace, fresh.trace))
        fail(std::string("after a reset ") + situation + ", step " + std::to_string(t) +
             " differs from a fresh instance");
      if (a.terminated || a.truncated) break;
    }
  };
  compare_after_reset(saw_termination ? "that followed a terminated episode" : "that followed a truncated episode");
  used.reset(options.seed + 8, 0);
  for (int t = 0; t < 5; ++t) {
    random_action(rng, spec, action);
    const auto r = used.step(action);
    if (r.terminated || r.truncated) break;
  }
  compare_after_reset("in the middle of an episode");
  return std::string(saw_termination ? "after a terminated episode" : "after a truncated episode (none terminated in " +
                                                                          std::to_string(steps) + " random steps)") +
         " and mid-episode, reset matched a fresh instance";
}

// A simulator without cameras refuses render() with std::invalid_argument; one with
// cameras renders each at a small size, one state twice to the same bytes, and refuses
// an unknown camera and a buffer of the wrong size with std::invalid_argument.
std::string check_rendering(const SimulatorMaker& make, const EnvSpec& spec, const SimulatorConformanceOptions& options) {
  SimulatorPtr sim = make_simulator(make);
  const std::vector<std::string> cameras = sim->cameras();
  constexpr int kWidth = 16, kHeight = 12;
  std::vector<std::uint8_t> rgb(kWidth * kHeight * 3), again(rgb.size()), short_buffer(5);
  const auto refuses = [&](const std::string& camera, std::span<std::uint8_t> buffer, const std::string& what) {
    try {
      sim->render(camera, kWidth, kHeight, buffer);
    } catch (const std::invalid_argument&) {
      return;
    }
    fail("render accepted " + what);
  };
  std::vector<float> observation(static_cast<std::size_t>(spec.observation_size));
  sim->reset(options.seed, 0, observation);
  if (cameras.empty()) {
    refuses("free", rgb, "a camera although cameras() is empty");
    return std::string("no cameras, and render refuses one");
  }
  refuses("no camera of this name", rgb, "an unknown camera");
  refuses(cameras.front(), short_buffer, "a buffer of the wrong size");
  for (const std::string& camera : cameras) {
    sim->render(camera, kWidth, kHeight, rgb);
    sim->render(camera, kWidth, kHeight, again);
    if (rgb != again) fail("camera '" + camera + "' rendered one state to different images");
  }
  return std::to_string(cameras.size()) + " camera(s) render one state to the same image; an unknown camera and a " +
         "wrong buffer are refused";
}

// Camera observations: after reset and after a step the images vary with the state
// somewhere in an episode (a fixed image carries no information), and a buffer of
// the wrong size is refused with std::invalid_argument. Without images,
// observe_images accepts the empty buffer.
std::string check_image_observations(const SimulatorMaker& make, const EnvSpec& spec,
                                     const SimulatorConformanceOptions& options) {
  Runner run(make, spec);
  run.reset(options.seed, 0);
  if (spec.images.empty()) {
    run.sim->observe_images({});
    return std::string("no camera images");
  }
  std::vector<std::uint8_t> wrong(run.pixels.size() + 1);
  try {
    run.sim->observe_images(wrong);
    fail("observe_images accepted a buffer of " + std::to_string(wrong.size()) + " bytes for " +
         std::to_string(spec.image_bytes));
  } catch (const std::invalid_argument&) {
  }
  const std::vector<std::uint8_t> first = run.pixels;
  Rng rng(options.seed);
  std::vector<float> action(static_cast<std::size_t>(spec.action_size));
  bool changed = false;
  for (int t = 0; t < std::min(spec.max_episode_steps, 50) && !changed; ++t) {
    random_action(rng, spec, action);
    const StepResult r = run.step(action);
    changed = run.pixels != first;
    if (r.terminated || r.truncated) break;
  }
  if (!changed) fail("the camera images did not change in 50 steps of random actions");
  return std::to_string(spec.images.size()) + " image group(s), " + std::to_string(spec.image_bytes) +
         " bytes, change with the state; a wrong buffer is refused";
}

}  // namespace

ConformanceReport check_simulator(const std::function<PluginPtr<Simulator>()>& make,
                                  const SimulatorConformanceOptions& options) {
  ConformanceReport report;
  report.subject = options.subject;
  EnvSpec spec;
  bool constructed = false;
  run_check(report, "construct", [&] {
    spec = make_simulator(make)->spec();
    constructed = true;
    return std::string("the factory made an instance");
  });
  if (!constructed) return report;
  bool spec_ok = false;
  run_check(report, "spec_consistency", [&] {
    auto detail = check_spec_consistency(make, spec);
    spec_ok = true;
    return detail;
  });
  if (!spec_ok) {
    report.checks.push_back({"remaining_checks", false, "skipped: the spec is inconsistent"});
    return report;
  }
  run_check(report, "reset_finite", [&] { return check_reset_finite(make, spec, options); });
  run_check(report, "determinism", [&] { return check_determinism(make, spec, options); });
  run_check(report, "reward_vector_length", [&] { return check_reward_vector(make, spec, options); });
  run_check(report, "clipping", [&] { return check_clipping(make, spec, options); });
  run_check(report, "wrong_size_action", [&] { return check_wrong_size_action(make, spec, options); });
  run_check(report, "termination_semantics", [&] { return check_termination_semantics(make, spec, options); });
  run_check(report, "finite_under_extreme_actions",
            [&] { return check_finite_under_extreme_actions(make, spec, options); });
  run_check(report, "reset_after_termination", [&] { return check_reset_after_termination(make, spec, options); });
  run_check(report, "rendering", [&] { return check_rendering(make, spec, options); });
  run_check(report, "image_observations", [&] { return check_image_observations(make, spec, options); });
  return report;
}

}  // namespace ho2
