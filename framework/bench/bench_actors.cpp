// Actor throughput: environment steps per second with the HO2 option policy in the
// loop (ho2::Actor: ActingPolicy::act, Simulator::step, the episode record and its
// append to the replay), next to the raw rate of the same simulator instance kind
// replaying the policy's own actions without the policy, measured in the same run
// (and, for reference, with uniformly random actions). The policy is
// configs/quickstart.toml's (HO2, torso 128-128, 4 options, multi-task heads,
// information asymmetry on goto_targets; every part sees the whole observation on
// the gym tasks, which have one group). Prints one "key value" line per figure:
//   <task>_raw_steps_per_s          Simulator::step alone, one thread, replaying 4096
//                                   actions the policy chose in a closed-loop pass
//   <task>_raw_random_steps_per_s   the same with uniformly random actions
//   <task>_actor_steps_per_s_t<T>   T actor threads together, each its own simulator
//   <task>_actor_ratio_t1           one actor thread over raw (target on goto_targets: >= 0.7)
//   <task>_raw_cpu_steps_per_s, <task>_actor_cpu_steps_per_s_t1, <task>_actor_cpu_ratio_t1
//                                   the same per second of the measuring thread's CPU
//                                   time: comparable when other jobs load the machine
//   <task>_policy_loop_cpu_steps_per_s  act + step alone, without the Actor's episode
//                                   record (CPU rate)
//   <task>_act_cpu_us_per_step      ActingPolicy::act alone, thread CPU microseconds per call
//   <task>_act_allocations_per_step heap allocations per act call (target: 0)
//   quickstart_end_to_end_env_steps_per_s   train(configs/quickstart.toml) for a short
//                                   budget (actors, learner, evaluation, checkpoint):
//                                   env steps over wall seconds
// <task> is <plugin>_<task>[_<body>]. An optional argument runs only the rows whose
// key prefix contains it (e.g. `bench_actors bullet`, `bench_actors quickstart`).
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <new>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "ho2/experiment_config.hpp"
#include "ho2/rng.hpp"
#include "ho2/runtime/actor.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/replay.hpp"
#include "ho2/runtime/trainer.hpp"
#include "ho2/threads.hpp"

// Heap allocations through operator new, counted to check that acting allocates
// nothing per step (replacing the global operator new replaces it for the shared
// libraries the program loads too).
namespace {
std::atomic<std::int64_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kSeconds = 1.0;  // each measurement
constexpr double kWarmupSeconds = 0.2;
constexpr int kBlock = 64;
constexpr std::int64_t kEndToEndSteps = 8000;  // quickstart budget: 6000 steps past min_replay 2000

struct Task {
  std::string key;
  std::vector<std::string> overrides;
};

std::vector<Task> tasks() {
  const std::vector<std::string> gym_groups = {"policy.option_groups=[]", "policy.controller_groups=[]",
                                               "policy.termination_groups=[]"};
  std::vector<Task> out;
  for (const char* plugin : {"mujoco", "bullet"})
    for (const char* body : {"ball", "ant"})
      out.push_back({std::string(plugin) + "_goto_targets_" + body,
                     {std::string("simulator.plugin=") + plugin, "simulator.task=goto_targets",
                      std::string("simulator.body=") + body,
                      // the HO2 paper's 0.05 s control step (20 Hz), not the quickstart's 0.2 s: the
                      // cheaper the physics step, the harder the 70% target
                      "simulator.substeps=5"}});
  for (const char* task : {"hopper", "walker2d", "halfcheetah", "ant"}) {
    Task t{std::string("mujoco_") + task, {"simulator.plugin=mujoco", std::string("simulator.task=") + task}};
    t.overrides.insert(t.overrides.end(), gym_groups.begin(), gym_groups.end());
    out.push_back(t);
  }
  return out;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Steps per second of wall time and of the measuring thread's CPU time (the latter
// stays meaningful when other jobs share the cores).
struct Rate {
  double wall = 0;
  double cpu = 0;
};

// Runs `block` (kBlock steps per call) until `seconds` have passed.
template <class Block>
Rate rate(double seconds, Block&& block) {
  std::int64_t steps = 0;
  const auto start = Clock::now();
  const double cpu = thread_cpu_seconds();
  double elapsed = 0;
  do {
    block();
    steps += kBlock;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < seconds);
  return {static_cast<double>(steps) / elapsed, static_cast<double>(steps) / (thread_cpu_seconds() - cpu)};
}

// Actions of the policy on one simulator instance (a closed-loop pass), so that the
// raw loop does the same physics work as the actors: uniformly random actions make
// the ant flail and push through more contacts than the policy's actions do.
std::vector<float> policy_actions(const ho2::Experiment& experiment, int steps) {
  auto sim = experiment.make_simulator();
  const ho2::EnvSpec& spec = sim->spec();
  ho2::ActingPolicy policy(experiment);
  ho2::Rng rng(5);
  ho2::OptionState state;
  std::vector<float> obs(static_cast<std::size_t>(spec.observation_size)), rewards(static_cast<std::size_t>(spec.num_tasks()));
  std::vector<float> actions(static_cast<std::size_t>(steps * spec.action_size));
  std::uint64_t episode = 0;
  sim->reset(episode, 0, obs);
  for (int t = 0; t < steps; ++t) {
    const std::span<float> a(actions.data() + static_cast<std::size_t>(t * spec.action_size),
                             static_cast<std::size_t>(spec.action_size));
    policy.act({obs}, static_cast<int>(episode % static_cast<std::uint64_t>(spec.num_tasks())), state, rng, false, a);
    const ho2::StepResult r = sim->step(a, obs, rewards);
    if (r.terminated || r.truncated) {
      ++episode;
      state = ho2::OptionState{};
      sim->reset(episode, static_cast<int>(episode % static_cast<std::uint64_t>(spec.num_tasks())), obs);
    }
  }
  return actions;
}

std::vector<float> random_actions(const ho2::EnvSpec& spec, int steps) {
  ho2::Rng rng(7);
  std::vector<float> actions(static_cast<std::size_t>(steps * spec.action_size));
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const std::size_t d = i % static_cast<std::size_t>(spec.action_size);
    actions[i] = static_cast<float>(spec.action_low[d] + rng.uniform() * (spec.action_high[d] - spec.action_low[d]));
  }
  return actions;
}

// Simulator::step alone on a fresh instance, replaying `actions` (episodes reset as
// the actors reset them), one thread.
Rate raw_rate(const ho2::Experiment& experiment, const std::vector<float>& actions, double seconds) {
  auto sim = experiment.make_simulator();
  const ho2::EnvSpec& spec = sim->spec();
  const std::size_t a_size = static_cast<std::size_t>(spec.action_size), count = actions.size() / a_size;
  std::vector<float> obs(static_cast<std::size_t>(spec.observation_size)), rewards(static_cast<std::size_t>(spec.num_tasks()));
  std::uint64_t episode = 0;
  std::size_t next = 0;
  sim->reset(episode, 0, obs);
  return rate(seconds, [&] {
    for (int i = 0; i < kBlock; ++i) {
      const std::span<const float> a(actions.data() + next * a_size, a_size);
      next = (next + 1) % count;
      const ho2::StepResult r = sim->step(a, obs, rewards);
      if (r.terminated || r.truncated) {
        ++episode;
        sim->reset(episode, static_cast<int>(episode % static_cast<std::uint64_t>(spec.num_tasks())), obs);
      }
    }
  });
}

// ActingPolicy::act then Simulator::step in one loop, without the Actor's episode
// record and replay append: separates the policy's cost from the bookkeeping's.
Rate policy_loop_rate(const ho2::Experiment& experiment, double seconds) {
  auto sim = experiment.make_simulator();
  const ho2::EnvSpec& spec = sim->spec();
  ho2::ActingPolicy policy(experiment);
  ho2::Rng rng(9);
  ho2::OptionState state;
  std::vector<float> obs(static_cast<std::size_t>(spec.observation_size)), rewards(static_cast<std::size_t>(spec.num_tasks()));
  std::vector<float> action(static_cast<std::size_t>(spec.action_size));
  std::uint64_t episode = 0;
  sim->reset(episode, 0, obs);
  return rate(seconds, [&] {
    for (int i = 0; i < kBlock; ++i) {
      policy.act({obs}, static_cast<int>(episode % static_cast<std::uint64_t>(spec.num_tasks())), state, rng, false, action);
      const ho2::StepResult r = sim->step(action, obs, rewards);
      if (r.terminated || r.truncated) {
        ++episode;
        state = ho2::OptionState{};
        sim->reset(episode, static_cast<int>(episode % static_cast<std::uint64_t>(spec.num_tasks())), obs);
      }
    }
  });
}

// T actors, each stepping its own simulator on its own thread, into one replay; the
// CPU rate is steps over the actor threads' CPU time summed.
Rate actor_rate(const ho2::Experiment& experiment, int threads, double seconds) {
  ho2::ReplayBuffer replay(experiment.env(), 200000);
  ho2::ReplayIntake intake(replay, nullptr);
  std::vector<std::unique_ptr<ho2::Actor>> actors;
  for (int i = 0; i < threads; ++i) actors.push_back(std::make_unique<ho2::Actor>(experiment, i, intake));
  std::atomic<bool> stop{false};
  std::vector<std::int64_t> steps(static_cast<std::size_t>(threads), 0);
  std::vector<double> cpu(static_cast<std::size_t>(threads), 0);
  std::vector<std::thread> pool;
  const auto start = Clock::now();
  for (int i = 0; i < threads; ++i)
    pool.emplace_back([&, i] {
      const auto k = static_cast<std::size_t>(i);
      const double cpu0 = thread_cpu_seconds();
      while (!stop.load(std::memory_order_relaxed)) {
        for (int n = 0; n < kBlock; ++n) actors[k]->step();
        steps[k] += kBlock;
      }
      cpu[k] = thread_cpu_seconds() - cpu0;
    });
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  stop = true;
  for (auto& t : pool) t.join();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  std::int64_t total = 0;
  double cpu_total = 0;
  for (int i = 0; i < threads; ++i) {
    total += steps[static_cast<std::size_t>(i)];
    cpu_total += cpu[static_cast<std::size_t>(i)];
  }
  return {static_cast<double>(total) / elapsed, static_cast<double>(total) / cpu_total};
}

// ActingPolicy::act alone on observations of a real episode: CPU microseconds per
// call (the thread's CPU time, so other jobs on the machine do not inflate it) and
// heap allocations per call (after a first call that sizes every buffer).
struct ActCost {
  double us = 0;
  double allocations = 0;
};
ActCost act_cost(const ho2::Experiment& experiment, double seconds) {
  auto sim = experiment.make_simulator();
  const ho2::EnvSpec& spec = sim->spec();
  ho2::ActingPolicy policy(experiment);
  std::vector<float> obs(static_cast<std::size_t>(spec.observation_size)), action(static_cast<std::size_t>(spec.action_size));
  sim->reset(1, 0, obs);
  ho2::OptionState state;
  ho2::Rng rng(3);
  policy.act({obs}, 0, state, rng, false, action);
  const std::int64_t allocations = g_allocations.load();
  std::int64_t calls = 0;
  const double cpu = thread_cpu_seconds();
  rate(seconds, [&] {
    for (int i = 0; i < kBlock; ++i) policy.act({obs}, 0, state, rng, false, action);
    calls += kBlock;
  });
  return {1e6 * (thread_cpu_seconds() - cpu) / static_cast<double>(calls),
          static_cast<double>(g_allocations.load() - allocations) / static_cast<double>(calls)};
}

bool selected(const std::string& key, const char* filter) {
  return filter == nullptr || key.find(filter) != std::string::npos;
}

void bench_task(const fs::path& quickstart, const Task& task) {
  const ho2::Experiment experiment(ho2::load_experiment(quickstart, task.overrides));
  const std::vector<float> actions = policy_actions(experiment, 4096);
  raw_rate(experiment, actions, kWarmupSeconds);
  const Rate raw = raw_rate(experiment, actions, kSeconds);
  const Rate raw_random = raw_rate(experiment, random_actions(experiment.env(), 4096), kSeconds);
  actor_rate(experiment, 1, kWarmupSeconds);
  const Rate t1 = actor_rate(experiment, 1, kSeconds);
  const Rate t2 = actor_rate(experiment, 2, kSeconds);
  const Rate loop = policy_loop_rate(experiment, kSeconds);
  const ActCost act = act_cost(experiment, kSeconds / 2);
  const char* k = task.key.c_str();
  std::printf("%s_raw_steps_per_s %.0f\n", k, raw.wall);
  std::printf("%s_raw_random_steps_per_s %.0f\n", k, raw_random.wall);
  std::printf("%s_actor_steps_per_s_t1 %.0f\n", k, t1.wall);
  std::printf("%s_actor_steps_per_s_t2 %.0f\n", k, t2.wall);
  std::printf("%s_actor_ratio_t1 %.3f\n", k, t1.wall / raw.wall);
  std::printf("%s_raw_cpu_steps_per_s %.0f\n", k, raw.cpu);
  std::printf("%s_actor_cpu_steps_per_s_t1 %.0f\n", k, t1.cpu);
  std::printf("%s_actor_cpu_ratio_t1 %.3f\n", k, t1.cpu / raw.cpu);
  std::printf("%s_policy_loop_cpu_steps_per_s %.0f\n", k, loop.cpu);
  std::printf("%s_act_cpu_us_per_step %.2f\n", k, act.us);
  std::printf("%s_act_allocations_per_step %.3f\n", k, act.allocations);
  std::fflush(stdout);
}

void bench_end_to_end(const fs::path& quickstart) {
  const fs::path dir = fs::temp_directory_path() / ("ho2_bench_actors_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const ho2::ExperimentConfig config =
      ho2::load_experiment(quickstart, {"runner.env_steps=" + std::to_string(kEndToEndSteps), "runner.eval_every=100000",
                                        "runner.log_every=2000", "runner.checkpoint_every=100000"});
  const ho2::TrainSummary s = ho2::train(config, dir);
  fs::remove_all(dir);
  std::printf("quickstart_end_to_end_env_steps %lld\n", static_cast<long long>(s.env_steps));
  std::printf("quickstart_end_to_end_learner_steps %lld\n", static_cast<long long>(s.learner_steps));
  std::printf("quickstart_end_to_end_wall_s %.2f\n", s.wall_s);
  std::printf("quickstart_end_to_end_env_steps_per_s %.0f\n", static_cast<double>(s.env_steps) / s.wall_s);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const char* filter = argc > 1 ? argv[1] : nullptr;
  const fs::path quickstart = fs::path(HO2_BENCH_SOURCE_DIR) / "configs" / "quickstart.toml";
  try {
    ho2::set_num_threads(1);  // actors run single-threaded kernels (the trainer sets the learner's)
    for (const Task& t : tasks())
      if (selected(t.key, filter)) bench_task(quickstart, t);
    if (selected("quickstart_end_to_end", filter)) bench_end_to_end(quickstart);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_actors: %s\n", e.what());
    return 1;
  }
  return 0;
}
