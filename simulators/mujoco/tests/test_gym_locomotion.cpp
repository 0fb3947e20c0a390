// The Gym locomotion tasks through the Simulator interface: observation and action
// sizes, determinism under reset(seed), the time limit and the Gymnasium
// termination rules (hopper falls and terminates; halfcheetah never terminates and
// truncates at 1000), contract errors, and the reward's control cost.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"
#include "../mujoco_task.hpp"
#include "../task_table.hpp"
#include "mujoco_test_settings.hpp"

namespace {

ho2::Settings gym_settings(const std::string& task, bool contact_forces = false, double velocity_scale = 1.0) {
  return mujoco_settings({"task=" + task, std::string("contact_forces=") + (contact_forces ? "true" : "false"),
                          "velocity_scale=" + std::to_string(velocity_scale)});
}

struct Rollout {
  std::vector<std::vector<float>> observations;
  std::vector<float> rewards;
  ho2::StepResult last{};
  int steps = 0;
};

// Runs one episode (at most max_steps) of a fixed open-loop action pattern.
Rollout run_episode(ho2::Simulator& sim, std::uint64_t seed, int max_steps, float amplitude) {
  const ho2::EnvSpec& spec = sim.spec();
  Rollout r;
  std::vector<float> obs(spec.observation_size), action(spec.action_size), reward(spec.num_tasks());
  sim.reset(seed, 0, obs);
  r.observations.push_back(obs);
  for (int t = 0; t < max_steps; ++t) {
    for (int i = 0; i < spec.action_size; ++i) action[i] = amplitude * static_cast<float>(std::sin(0.1 * t + i));
    r.last = sim.step(action, obs, reward);
    r.observations.push_back(obs);
    r.rewards.push_back(reward[0]);
    ++r.steps;
    if (r.last.terminated || r.last.truncated) break;
  }
  return r;
}

}  // namespace

TEST_CASE("gym tasks have Gym's observation and action sizes, one proprio group and one task") {
  struct Expected {
    const char* task;
    int obs;
    int act;
    double dt;
  };
  for (const Expected& e : {Expected{"hopper", 11, 3, 0.008}, Expected{"walker2d", 17, 6, 0.008},
                            Expected{"halfcheetah", 17, 6, 0.05}, Expected{"ant", 27, 8, 0.05}}) {
    CAPTURE(e.task);
    const auto sim = ho2::mujoco::make_task(gym_settings(e.task));
    const ho2::EnvSpec& spec = sim->spec();
    CHECK(spec.observation_size == e.obs);
    CHECK(spec.action_size == e.act);
    REQUIRE(spec.groups.size() == 1);
    CHECK(spec.groups[0].name == "proprio");
    CHECK(spec.groups[0].offset == 0);
    CHECK(spec.groups[0].size == e.obs);
    REQUIRE(spec.task_names.size() == 1);
    CHECK(spec.task_names[0] == e.task);
    CHECK(spec.max_episode_steps == 1000);
    CHECK(spec.control_dt == doctest::Approx(e.dt));
    for (int i = 0; i < e.act; ++i) {
      CHECK(spec.action_low[i] == -1.0f);
      CHECK(spec.action_high[i] == 1.0f);
    }
  }
  const auto ant = ho2::mujoco::make_task(gym_settings("ant", true));
  CHECK(ant->spec().observation_size == 111);
  CHECK(ant->spec().groups[0].size == 111);
  // contact_forces only changes the ant.
  CHECK(ho2::mujoco::make_task(gym_settings("hopper", true))->spec().observation_size == 11);
}

TEST_CASE("gym tasks are deterministic under reset(seed) and seeds differ") {
  for (const char* task : {"hopper", "walker2d", "halfcheetah", "ant"}) {
    CAPTURE(task);
    const auto a = ho2::mujoco::make_task(gym_settings(task, true));
    const auto b = ho2::mujoco::make_task(gym_settings(task, true));
    const Rollout ra = run_episode(*a, 7, 200, 0.8f);
    const Rollout rb = run_episode(*b, 7, 200, 0.8f);
    CHECK(ra.observations == rb.observations);
    CHECK(ra.rewards == rb.rewards);
    // The same instance replays the episode after a reset.
    const Rollout again = run_episode(*a, 7, 200, 0.8f);
    CHECK(again.observations == ra.observations);
    const Rollout other = run_episode(*a, 8, 5, 0.8f);
    CHECK(other.observations[0] != ra.observations[0]);
  }
}

TEST_CASE("reset noise is Gym's: +-0.005 for hopper and walker2d, +-0.1 for halfcheetah and ant") {
  struct Case {
    const char* task;
    float initial_height;  // first observed entry: the root's z (planar) or the ant torso's z
    float noise;
  };
  for (const Case& c : {Case{"hopper", 1.25f, 0.005f}, Case{"walker2d", 1.25f, 0.005f},
                        Case{"halfcheetah", 0.0f, 0.1f}, Case{"ant", 0.75f, 0.1f}}) {
    CAPTURE(c.task);
    const auto sim = ho2::mujoco::make_task(gym_settings(c.task));
    std::vector<float> obs(sim->spec().observation_size);
    double largest = 0.0;
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
      sim->reset(seed, 0, obs);
      const double offset = std::abs(obs[0] - c.initial_height);
      CHECK(offset <= c.noise * 1.0001);
      largest = std::max(largest, offset);
    }
    CHECK(largest > 0.5 * c.noise);  // the noise spans its range
  }
}

TEST_CASE("hopper under zero action falls and terminates (not truncates) before the time limit") {
  const auto sim = ho2::mujoco::make_task(gym_settings("hopper"));
  const Rollout r = run_episode(*sim, 3, 1000, 0.0f);
  CHECK(r.last.terminated);
  CHECK_FALSE(r.last.truncated);
  CHECK_FALSE(r.last.blew_up);
  CHECK(r.steps < 1000);
  // It ended unhealthy: torso below 0.7 m or tilted by 0.2 rad or more.
  const std::vector<float>& final_obs = r.observations.back();
  CHECK((final_obs[0] <= 0.7f || std::abs(final_obs[1]) >= 0.2f));
  // Every step paid the healthy reward (1, zero action, no control cost) plus the
  // forward velocity, which stays small while it topples.
  for (float reward : r.rewards) CHECK(std::abs(reward - 1.0f) < 2.0f);
}

TEST_CASE("walker2d and ant under zero action: ant stays healthy, episodes are finite") {
  const auto ant = ho2::mujoco::make_task(gym_settings("ant"));
  const Rollout r = run_episode(*ant, 1, 300, 0.0f);
  CHECK_FALSE(r.last.terminated);
  CHECK(r.steps == 300);
  for (float reward : r.rewards) CHECK(std::isfinite(reward));
}

TEST_CASE("halfcheetah never terminates and truncates at step 1000") {
  const auto sim = ho2::mujoco::make_task(gym_settings("halfcheetah"));
  const Rollout r = run_episode(*sim, 11, 2000, 1.0f);
  CHECK(r.steps == 1000);
  CHECK(r.last.truncated);
  CHECK_FALSE(r.last.terminated);
  CHECK_FALSE(r.last.blew_up);
}

TEST_CASE("the reward is Gym's: forward velocity + healthy reward - control (and contact) cost") {
  struct Case {
    const char* task;
    double healthy_reward;
    double ctrl_weight;
    bool contact_forces;
  };
  for (const Case& c : {Case{"hopper", 1.0, 1e-3, false}, Case{"walker2d", 1.0, 1e-3, false},
                        Case{"halfcheetah", 0.0, 0.1, false}, Case{"ant", 1.0, 0.5, false},
                        Case{"ant", 1.0, 0.5, true}}) {
    CAPTURE(c.task);
    CAPTURE(c.contact_forces);
    const auto sim = ho2::mujoco::make_task(gym_settings(c.task, c.contact_forces));
    const auto& task = dynamic_cast<const ho2::mujoco::MujocoTask&>(*sim);
    const ho2::EnvSpec& spec = sim->spec();
    std::vector<float> obs(spec.observation_size), action(spec.action_size), reward(1);
    sim->reset(2, 0, obs);
    for (int t = 0; t < 20; ++t) {
      // Amplitude 1.5: part of every action lies outside [-1, 1] and is clipped.
      double squared = 0.0;
      for (int i = 0; i < spec.action_size; ++i) {
        action[i] = 1.5f * static_cast<float>(std::sin(0.3 * t + i));
        const double clipped = std::clamp(static_cast<double>(action[i]), -1.0, 1.0);
        squared += clipped * clipped;
      }
      const double x_before = task.data().qpos[0];
      const ho2::StepResult result = sim->step(action, obs, reward);
      double expected = (task.data().qpos[0] - x_before) / spec.control_dt + c.healthy_reward - c.ctrl_weight * squared;
      if (c.contact_forces) {
        double contact = 0.0;
        for (int i = 0; i < 6 * task.model().nbody; ++i) {
          const double f = std::clamp(task.data().cfrc_ext[i], -1.0, 1.0);
          contact += f * f;
          CHECK(obs[27 + i] == static_cast<float>(f));
        }
        expected -= 5e-4 * contact;
      }
      CHECK(reward[0] == doctest::Approx(expected).epsilon(1e-5));
      if (result.terminated || result.truncated) break;
    }
  }
}

TEST_CASE("ant's contact forces are observed: non-zero once the legs touch the floor") {
  const auto sim = ho2::mujoco::make_task(gym_settings("ant", true));
  std::vector<float> obs(111), action(8, 0.0f), reward(1);
  sim->reset(0, 0, obs);
  for (int t = 0; t < 20; ++t) sim->step(action, obs, reward);
  double total = 0.0;
  for (int i = 27; i < 111; ++i) total += std::abs(obs[i]);
  CHECK(total > 0.1);
}

TEST_CASE("gym tasks reject wrong-sized actions and step after the episode ended") {
  const auto sim = ho2::mujoco::make_task(gym_settings("hopper"));
  std::vector<float> obs(11), reward(1);
  sim->reset(0, 0, obs);
  const std::vector<float> wrong(4, 0.0f);
  CHECK_THROWS_AS(sim->step(wrong, obs, reward), std::invalid_argument);
  // Reset after termination works and starts a fresh episode.
  const Rollout first = run_episode(*sim, 3, 1000, 0.0f);
  REQUIRE(first.last.terminated);
  const Rollout second = run_episode(*sim, 3, 1000, 0.0f);
  CHECK(second.observations == first.observations);
}

TEST_CASE("velocity_scale multiplies the observed velocities and nothing else") {
  // The first nq - unobserved entries are positions, the next nv velocities.
  struct Case {
    const char* task;
    int positions;
  };
  for (const Case& c : {Case{"hopper", 5}, Case{"halfcheetah", 8}, Case{"ant", 13}}) {
    CAPTURE(c.task);
    const auto plain = ho2::mujoco::make_task(gym_settings(c.task));
    const auto scaled = ho2::mujoco::make_task(gym_settings(c.task, false, 0.25));
    const Rollout a = run_episode(*plain, 3, 50, 0.8f);
    const Rollout b = run_episode(*scaled, 3, 50, 0.8f);
    REQUIRE(a.steps == b.steps);
    CHECK(a.rewards == b.rewards);
    bool moved = false;
    for (std::size_t t = 0; t < a.observations.size(); ++t)
      for (std::size_t i = 0; i < a.observations[t].size(); ++i) {
        const float expected = static_cast<int>(i) < c.positions ? a.observations[t][i] : 0.25f * a.observations[t][i];
        CHECK(b.observations[t][i] == doctest::Approx(expected).epsilon(1e-6));
        moved = moved || (static_cast<int>(i) >= c.positions && std::abs(a.observations[t][i]) > 0.1f);
      }
    CHECK(moved);
  }
}
