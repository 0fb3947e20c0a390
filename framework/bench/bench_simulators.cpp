// Steps per second of every simulator task through the plugin interface, next to
// a raw loop of the physics engine on the same model in the same run (one thread,
// random actions in the action bounds). Prints one "key value" line per figure:
//   <backend>_<task>[_<body>]_steps_per_s      control steps/s via the plugin
//   <backend>_<task>[_<body>]_raw_steps_per_s  control steps/s of the raw engine loop
//   <backend>_<task>[_<body>]_ratio            plugin over raw (target: >= 0.8)
// Tasks are discovered from the plugin's `task` setting choices; bodies from the
// `body` choices for the tasks that take one. The plugin module is loaded from the
// build's plugins folder through the loader, as a run would load it; the raw loop
// gets the very same mjModel by building the task from the plugin's sources, which
// the bench links (a program may; a plugin may not).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mujoco.h>

#include "ho2/experiment_config.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/rng.hpp"
#include "ho2/simulator.hpp"
#include "bullet_scene.hpp"
#include "mujoco_task.hpp"
#include "task_table.hpp"

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kSecondsPerLoop = 0.6;  // each of plugin and raw, per task
constexpr double kWarmupSeconds = 0.1;
constexpr int kActionTable = 1024;       // pre-drawn actions, replayed by both loops

// The tasks whose variants are chosen by a `body` setting.
constexpr std::string_view kBodyTasks[] = {"goto_targets"};

struct Row {
  std::string name;
  double plugin_steps_per_s = 0;
  double raw_steps_per_s = 0;
};

void print(const Row& row) {
  std::printf("%s_steps_per_s %.0f\n", row.name.c_str(), row.plugin_steps_per_s);
  std::printf("%s_raw_steps_per_s %.0f\n", row.name.c_str(), row.raw_steps_per_s);
  std::printf("%s_ratio %.3f\n", row.name.c_str(), row.plugin_steps_per_s / row.raw_steps_per_s);
  std::fflush(stdout);
}

std::vector<float> random_actions(const ho2::EnvSpec& spec, std::uint64_t seed) {
  ho2::Rng rng(seed);
  std::vector<float> actions(static_cast<std::size_t>(kActionTable) * spec.action_size);
  for (int i = 0; i < kActionTable; ++i)
    for (int j = 0; j < spec.action_size; ++j)
      actions[i * spec.action_size + j] = static_cast<float>(
          spec.action_low[j] + rng.uniform() * (spec.action_high[j] - spec.action_low[j]));
  return actions;
}

// Runs `step_block` (which advances 64 control steps) until `seconds` have passed;
// returns control steps per second.
template <class StepBlock>
double steps_per_second(double seconds, StepBlock&& step_block) {
  constexpr int kBlock = 64;
  long steps = 0;
  const auto start = Clock::now();
  double elapsed = 0;
  do {
    step_block(kBlock);
    steps += kBlock;
    elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  } while (elapsed < seconds);
  return static_cast<double>(steps) / elapsed;
}

double plugin_steps_per_second(ho2::Simulator& sim, const std::vector<float>& actions, double seconds) {
  const ho2::EnvSpec& spec = sim.spec();
  std::vector<float> obs(spec.observation_size), rewards(spec.num_tasks());
  std::uint64_t episode = 0;
  int next = 0;
  sim.reset(episode, 0, obs);
  return steps_per_second(seconds, [&](int n) {
    for (int i = 0; i < n; ++i) {
      const std::span<const float> a(actions.data() + next * spec.action_size, spec.action_size);
      next = (next + 1) % kActionTable;
      const ho2::StepResult r = sim.step(a, obs, rewards);
      if (r.terminated || r.truncated) {
        ++episode;
        sim.reset(episode, static_cast<int>(episode % spec.num_tasks()), obs);
      }
    }
  });
}

// The raw engine loop: the same model, state and actions, frame_skip mj_step calls
// per control step, nothing else.
double raw_mujoco_steps_per_second(const ho2::mujoco::MujocoTask& task, const std::vector<float>& actions,
                                   double seconds) {
  const mjModel* m = &task.model();
  mjData* d = mj_copyData(nullptr, m, &task.data());
  const int nu = m->nu;
  const int frame_skip = static_cast<int>(std::lround(task.spec().control_dt / m->opt.timestep));
  int next = 0;
  const double sps = steps_per_second(seconds, [&](int n) {
    for (int i = 0; i < n; ++i) {
      const float* a = actions.data() + next * nu;
      next = (next + 1) % kActionTable;
      for (int j = 0; j < nu; ++j) d->ctrl[j] = a[j];
      for (int k = 0; k < frame_skip; ++k) mj_step(m, d);
    }
  });
  mj_deleteData(d);
  return sps;
}

std::vector<std::string> choices_of(const ho2::PluginInfo& info, const std::string& setting) {
  for (const ho2::SettingInfo& s : info.settings)
    if (s.name == setting) return s.choices;
  return {};
}

void bench_mujoco(const std::filesystem::path& plugin_dir) {
  const auto library = ho2::PluginLibrary::open(plugin_dir / "libho2_mujoco.so");
  const ho2::PluginInfo* info = library->find(ho2::PluginKind::Simulator, "mujoco");
  if (info == nullptr) throw std::runtime_error("libho2_mujoco.so has no simulator 'mujoco'");
  for (const std::string& task : choices_of(*info, "task")) {
    const bool has_body = std::find(std::begin(kBodyTasks), std::end(kBodyTasks), task) != std::end(kBodyTasks);
    std::vector<std::string> bodies = has_body ? choices_of(*info, "body") : std::vector<std::string>{""};
    for (const std::string& body : bodies) {
      std::vector<std::string> assignments = {"task=" + task};
      if (!body.empty()) assignments.push_back("body=" + body);
      const ho2::Settings settings = ho2::resolve_settings(info->settings, "simulator", assignments);

      auto plugin_sim = library->create_simulator("mujoco", settings);
      const std::vector<float> actions = random_actions(plugin_sim->spec(), 1);
      plugin_steps_per_second(*plugin_sim, actions, kWarmupSeconds);
      Row row{"mujoco_" + task + (body.empty() ? "" : "_" + body)};
      row.plugin_steps_per_s = plugin_steps_per_second(*plugin_sim, actions, kSecondsPerLoop);

      auto local = ho2::mujoco::make_task(settings);
      auto* task_sim = dynamic_cast<ho2::mujoco::MujocoTask*>(local.get());
      if (task_sim == nullptr) throw std::runtime_error("mujoco task '" + task + "' is not a MujocoTask");
      std::vector<float> obs(task_sim->spec().observation_size);
      task_sim->reset(0, 0, obs);
      raw_mujoco_steps_per_second(*task_sim, actions, kWarmupSeconds);
      row.raw_steps_per_s = raw_mujoco_steps_per_second(*task_sim, actions, kSecondsPerLoop);
      print(row);
    }
  }
}

// The raw Bullet loop: the scene the plugin builds for an episode (world, walls,
// body; simulators/bullet/bullet_scene.hpp), `substeps` x { motor torques;
// stepSimulation } per control step, nothing else: no sensors, observation,
// reward or blow-up checks.
double raw_bullet_steps_per_second(const ho2::Settings& settings, const std::vector<float>& actions,
                                   int action_size, double seconds) {
  ho2::BulletSceneConfig config;
  config.body = settings.get_string("body") == "ant" ? ho2::BulletBodyKind::Ant : ho2::BulletBodyKind::Ball;
  config.room_half_size = settings.get_float("room_half_size");
  config.physics_dt = settings.get_float("physics_dt");
  config.substeps = static_cast<int>(settings.get_int("substeps"));
  ho2::BulletScene scene(config, ho2::BulletSpawn{});
  int next = 0;
  return steps_per_second(seconds, [&](int n) {
    for (int i = 0; i < n; ++i) {
      const std::span<const float> a(actions.data() + next * action_size, action_size);
      next = (next + 1) % kActionTable;
      for (int k = 0; k < config.substeps; ++k) {
        scene.body().apply_action(a);
        scene.world().stepSimulation(config.physics_dt, 0);
      }
    }
  });
}

void bench_bullet(const std::filesystem::path& plugin_dir) {
  const auto library = ho2::PluginLibrary::open(plugin_dir / "libho2_bullet.so");
  const ho2::PluginInfo* info = library->find(ho2::PluginKind::Simulator, "bullet");
  if (info == nullptr) throw std::runtime_error("libho2_bullet.so has no simulator 'bullet'");
  for (const std::string& task : choices_of(*info, "task")) {
    for (const std::string& body : choices_of(*info, "body")) {
      const ho2::Settings settings =
          ho2::resolve_settings(info->settings, "simulator", {"task=" + task, "body=" + body});
      auto sim = library->create_simulator("bullet", settings);
      const int action_size = sim->spec().action_size;
      const std::vector<float> actions = random_actions(sim->spec(), 1);
      plugin_steps_per_second(*sim, actions, kWarmupSeconds);
      Row row{"bullet_" + task + "_" + body};
      row.plugin_steps_per_s = plugin_steps_per_second(*sim, actions, kSecondsPerLoop);
      raw_bullet_steps_per_second(settings, actions, action_size, kWarmupSeconds);
      row.raw_steps_per_s = raw_bullet_steps_per_second(settings, actions, action_size, kSecondsPerLoop);
      print(row);
    }
  }
}

}  // namespace

int main() {
  try {
    bench_mujoco(HO2_BENCH_PLUGIN_DIR);
    bench_bullet(HO2_BENCH_PLUGIN_DIR);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_simulators: %s\n", e.what());
    return 1;
  }
  return 0;
}
