// goto_targets on MuJoCo: observation sizes (Table 9), determinism, finite outputs
// under extreme random actions, and scripted behaviour showing the physics is real.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ho2/experiment_config.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/rng.hpp"
#include "ho2/simulator.hpp"
#include "mujoco_simulator.hpp"
#include "task_table.hpp"
#include "mujoco_test_settings.hpp"

namespace {

using ho2::Simulator;

std::unique_ptr<Simulator> make_goto(const std::string& body, std::vector<std::string> extra = {}) {
  extra.push_back("task=goto_targets");
  extra.push_back("body=" + body);
  return std::make_unique<ho2::mujoco::MujocoSimulator>(mujoco_settings(extra));
}

struct Episode {
  std::vector<float> obs, rewards;
  explicit Episode(const Simulator& sim)
      : obs(sim.spec().observation_size), rewards(sim.spec().num_tasks()) {}
};

bool finite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

// Observation group slices.
float at(const Simulator& sim, const std::vector<float>& obs, const char* group, int i) {
  return obs[sim.spec().group(group)->offset + i];
}

struct BodyShape {
  const char* body;
  int proprio;
  int actions;
};
constexpr BodyShape kShapes[] = {{"ball", 16, 2}, {"ant", 41, 8}, {"quad", 57, 12}};

}  // namespace

TEST_CASE("goto_targets observation and action sizes follow Table 9") {
  for (const BodyShape& shape : kShapes) {
    CAPTURE(shape.body);
    auto sim = make_goto(shape.body);
    const ho2::EnvSpec& spec = sim->spec();
    REQUIRE(spec.groups.size() == 3);
    CHECK(spec.groups[0].name == "proprio");
    CHECK(spec.groups[0].size == shape.proprio);
    CHECK(spec.groups[1].name == "targets");
    CHECK(spec.groups[1].size == 9);
    CHECK(spec.groups[2].name == "task");
    CHECK(spec.groups[2].size == 3);
    CHECK(spec.observation_size == shape.proprio + 12);
    CHECK(spec.action_size == shape.actions);
    CHECK(spec.num_tasks() == 3);
    CHECK(spec.control_dt == doctest::Approx(0.05));
    CHECK(spec.max_episode_steps == 400);
    for (int i = 0; i < spec.action_size; ++i) {
      CHECK(spec.action_low[i] == -1.0f);
      CHECK(spec.action_high[i] == 1.0f);
    }
  }
}

TEST_CASE("goto_targets is deterministic under reset(seed) and differs across seeds") {
  for (const BodyShape& shape : kShapes) {
    CAPTURE(shape.body);
    auto a = make_goto(shape.body);
    auto b = make_goto(shape.body);
    Episode ea(*a), eb(*b);
    a->reset(7, 1, ea.obs);
    b->reset(7, 1, eb.obs);
    CHECK(ea.obs == eb.obs);
    ho2::Rng rng(3);
    std::vector<float> action(a->spec().action_size);
    for (int t = 0; t < 100; ++t) {
      for (float& x : action) x = static_cast<float>(2 * rng.uniform() - 1);
      const auto ra = a->step(action, ea.obs, ea.rewards);
      const auto rb = b->step(action, eb.obs, eb.rewards);
      REQUIRE(ea.obs == eb.obs);
      REQUIRE(ea.rewards == eb.rewards);
      REQUIRE(ra.terminated == rb.terminated);
      if (ra.terminated || ra.truncated) break;
    }
    std::vector<float> other(a->spec().observation_size);
    b->reset(8, 1, other);
    a->reset(7, 1, ea.obs);
    CHECK(other != ea.obs);
  }
}

TEST_CASE("goto_targets stays finite under extreme random actions and resets after every ending") {
  for (const BodyShape& shape : kShapes) {
    CAPTURE(shape.body);
    auto sim = make_goto(shape.body);
    Episode e(*sim);
    ho2::Rng rng(11);
    std::vector<float> action(sim->spec().action_size);
    int episodes = 0, blow_ups = 0;
    sim->reset(1, 0, e.obs);
    for (int t = 0; t < 3000; ++t) {
      for (float& x : action) x = static_cast<float>(20 * rng.uniform() - 10);  // far outside [-1, 1]
      const auto r = sim->step(action, e.obs, e.rewards);
      REQUIRE(finite(e.obs));
      REQUIRE(finite(e.rewards));
      if (r.blew_up) ++blow_ups;
      if (r.terminated || r.truncated) {
        ++episodes;
        sim->reset(100 + t, episodes % 3, e.obs);
        REQUIRE(finite(e.obs));
      }
    }
    CHECK(episodes >= 1);
    CHECK(blow_ups == 0);
  }
}

TEST_CASE("goto_targets rejects wrong-sized actions and unknown bodies") {
  auto sim = make_goto("ant");
  Episode e(*sim);
  sim->reset(1, 0, e.obs);
  std::vector<float> short_action(7, 0.0f);
  CHECK_THROWS_AS(sim->step(short_action, e.obs, e.rewards), std::invalid_argument);
  CHECK_THROWS(make_goto("snake"));
  CHECK_THROWS(make_goto("ball", {"model_dir=\"/nonexistent\""}));
}

TEST_CASE("ball: roll torque rolls the ball forward along its heading") {
  auto sim = make_goto("ball");
  Episode e(*sim);
  sim->reset(5, 0, e.obs);
  // Target 0's ego-centric forward coordinate falls by the distance rolled forward.
  const float forward_before = at(*sim, e.obs, "targets", 0);
  const float left_before = at(*sim, e.obs, "targets", 1);
  const std::vector<float> roll_forward = {0.0f, 1.0f};
  for (int t = 0; t < 20; ++t) {  // 1 s
    const auto r = sim->step(roll_forward, e.obs, e.rewards);
    REQUIRE(!r.blew_up);
    if (r.terminated) break;
  }
  const float moved = forward_before - at(*sim, e.obs, "targets", 0);
  CHECK(moved > 0.5f);
  CHECK(std::abs(at(*sim, e.obs, "targets", 1) - left_before) < 0.1f * moved);
  CHECK(at(*sim, e.obs, "proprio", 13) > 0.5f);  // velocimeter: forward speed
  CHECK(at(*sim, e.obs, "proprio", 0) == doctest::Approx(0.25f).epsilon(0.02));  // rests on the floor
}

TEST_CASE("ball: steering at the active target reaches it and pays +60 with success, without ending the episode") {
  auto sim = make_goto("ball");
  Episode e(*sim);
  for (int task = 0; task < 3; ++task) {
    CAPTURE(task);
    sim->reset(21 + task, task, e.obs);
    bool success = false;
    for (int t = 0; t < sim->spec().max_episode_steps; ++t) {
      const float forward = at(*sim, e.obs, "targets", 3 * task);
      const float left = at(*sim, e.obs, "targets", 3 * task + 1);
      const float bearing = std::atan2(left, forward);
      const float yaw_rate = at(*sim, e.obs, "proprio", 6);
      const std::vector<float> action = {2.0f * bearing - 0.3f * yaw_rate, std::abs(bearing) < 0.5f ? 1.0f : 0.2f};
      const auto r = sim->step(action, e.obs, e.rewards);
      REQUIRE(!r.blew_up);
      REQUIRE(!r.terminated);  // success never ends a goto episode
      if (r.success) {
        success = true;
        CHECK(e.rewards[task] == 60.0f);
        CHECK(!r.truncated);
        break;
      }
      CHECK(e.rewards[task] == 0.0f);
      REQUIRE(!r.truncated);
    }
    CHECK(success);
  }
}

TEST_CASE("ant and quad: zero action keeps the body upright on its legs") {
  for (const char* body : {"ant", "quad"}) {
    CAPTURE(body);
    auto sim = make_goto(body);
    Episode e(*sim);
    sim->reset(3, 2, e.obs);
    const std::vector<float> zero(sim->spec().action_size, 0.0f);
    for (int t = 0; t < 200; ++t) {  // 10 s
      const auto r = sim->step(zero, e.obs, e.rewards);
      REQUIRE(!r.blew_up);
      if (r.terminated) break;
    }
    CHECK(at(*sim, e.obs, "proprio", 3) > 0.95f);  // torso z axis, world z component
    CHECK(at(*sim, e.obs, "proprio", 0) > 0.3f);   // torso (radius 0.25) clear of the floor
    // At rest the accelerometer reads gravity, +9.81 along the torso's z axis.
    const int acc = std::string(body) == "ant" ? 32 : 40;
    CHECK(at(*sim, e.obs, "proprio", acc + 2) == doctest::Approx(9.81f).epsilon(0.05));
  }
}

TEST_CASE("ant and quad: a foot inside the active target's square pays +60 with success, never termination") {
  // Targets may spawn 0.75 m from the spawn point, within the legs' reach (feet
  // rest about 1 m from the torso centre): seeds where a target square holds a
  // foot right after spawning show the reward, and success only for the active task.
  for (const char* body : {"ant", "quad"}) {
    CAPTURE(body);
    auto sim = make_goto(body, {"min_spacing=0.75"});
    Episode e(*sim);
    const std::vector<float> zero(sim->spec().action_size, 0.0f);
    int found = 0;
    for (std::uint64_t seed = 1; seed < 400 && found < 3; ++seed) {
      sim->reset(seed, 0, e.obs);
      sim->step(zero, e.obs, e.rewards);
      const auto hit = std::find(e.rewards.begin(), e.rewards.end(), 60.0f);
      if (hit == e.rewards.end()) continue;
      const int reached = static_cast<int>(hit - e.rewards.begin());
      for (int task = 0; task < 3; ++task) {
        sim->reset(seed, task, e.obs);
        const auto r = sim->step(zero, e.obs, e.rewards);
        CHECK(e.rewards[reached] == 60.0f);
        CHECK(!r.terminated);
        if (task == reached)
          CHECK(r.success);
        else if (e.rewards[task] == 0.0f)
          CHECK(!r.success);
      }
      ++found;
    }
    CHECK(found == 3);
  }
}

TEST_CASE("a physics blow-up truncates with blew_up, reports finite values and allows a reset") {
  // A copy of the ball model with an absurd roll gear, in its own model_dir: the
  // spin explodes past the speed limit within a few steps.
  const std::filesystem::path source = std::filesystem::path(HO2_SOURCE_DIR) / "simulators/mujoco/models";
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ho2_test_goto_blowup";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(source / "goto_room.xml", dir / "goto_room.xml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(source / "goto_ball.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string gear = "name=\"roll\" joint=\"roll\" gear=\"2\"";
  REQUIRE(xml.find(gear) != std::string::npos);
  xml.replace(xml.find(gear), gear.size(), "name=\"roll\" joint=\"roll\" gear=\"1e9\"");
  std::ofstream(dir / "goto_ball.xml") << xml;

  // MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working
  // folder: keep it in the temporary one.
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  auto sim = make_goto("ball", {"model_dir=\"" + dir.string() + "\""});
  Episode e(*sim);
  sim->reset(1, 0, e.obs);
  const std::vector<float> spin = {0.0f, 1.0f};
  ho2::StepResult r;
  int steps = 0;
  for (; steps < 50 && !r.blew_up; ++steps) {
    r = sim->step(spin, e.obs, e.rewards);
    REQUIRE(finite(e.obs));
    REQUIRE(finite(e.rewards));
  }
  CHECK(r.blew_up);
  CHECK(r.truncated);
  CHECK(!r.terminated);
  CHECK(steps < 5);
  CHECK(std::all_of(e.rewards.begin(), e.rewards.end(), [](float x) { return x == 0.0f; }));
  CHECK_THROWS_AS(sim->step(spin, e.obs, e.rewards), std::logic_error);  // the episode is over
  sim->reset(2, 1, e.obs);
  CHECK(finite(e.obs));
  const std::vector<float> still = {0.0f, 0.0f};
  CHECK(!sim->step(still, e.obs, e.rewards).blew_up);
  std::filesystem::current_path(cwd);
  std::filesystem::remove_all(dir);
}

TEST_CASE("substeps sets the control step and max_episode_steps the time limit") {
  // One control step of 20 substeps is the same physics as 4 steps of 5 substeps
  // under the same action, so the observations agree exactly.
  auto coarse = make_goto("ball", {"substeps=20", "max_episode_steps=7"});
  auto fine = make_goto("ball");
  CHECK(coarse->spec().max_episode_steps == 7);
  Episode ec(*coarse), ef(*fine);
  coarse->reset(5, 1, ec.obs);
  fine->reset(5, 1, ef.obs);
  const std::vector<float> action = {0.3f, 1.0f};
  for (int t = 0; t < 7; ++t) {
    const auto rc = coarse->step(action, ec.obs, ec.rewards);
    ho2::StepResult rf;
    for (int k = 0; k < 4; ++k) rf = fine->step(action, ef.obs, ef.rewards);
    REQUIRE(ec.obs == ef.obs);
    CHECK(rc.truncated == (t == 6));
  }
}
