// Offscreen rendering through EGL (Mesa's llvmpipe, no display): a frame is not
// blank, the same state gives the same bytes from one renderer, from a second one and
// from renderers on concurrent threads, a changed state gives another frame, a
// renderer built on one thread renders on another, an unknown camera is refused with
// the model's camera names, and MuJoCo's fatal errors become exceptions.
#include <doctest/doctest.h>

#include <cstdint>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../mujoco_errors.hpp"
#include "../mujoco_task.hpp"
#include "../render/offscreen_renderer.hpp"
#include "../task_table.hpp"
#include "ho2/settings.hpp"
#include "mujoco_test_settings.hpp"

namespace {

using ho2::mujoco::MujocoTask;
using ho2::mujoco::OffscreenRenderer;
using ho2::mujoco::RenderSettings;
using Image = std::vector<std::uint8_t>;

constexpr RenderSettings kSmall{32, 24, 0, 512};

std::unique_ptr<ho2::Simulator> hopper() {
  return ho2::mujoco::make_task(mujoco_settings({"task=hopper"}));
}

const MujocoTask& task_of(const ho2::Simulator& sim) { return dynamic_cast<const MujocoTask&>(sim); }

// The hopper after `steps` steps of a fixed action from reset(seed), or fewer when
// it falls before.
std::unique_ptr<ho2::Simulator> hopper_after(int steps, std::uint64_t seed = 3) {
  auto sim = hopper();
  std::vector<float> obs(static_cast<std::size_t>(sim->spec().observation_size)), rewards(1);
  const std::vector<float> action(static_cast<std::size_t>(sim->spec().action_size), 0.5f);
  sim->reset(seed, 0, obs);
  for (int i = 0; i < steps; ++i) {
    const ho2::StepResult r = sim->step(action, obs, rewards);
    if (r.terminated || r.truncated) break;
  }
  return sim;
}

Image render(OffscreenRenderer& renderer, const ho2::Simulator& sim) {
  Image rgb(static_cast<std::size_t>(kSmall.width * kSmall.height * 3));
  renderer.render(task_of(sim).data(), renderer.camera_id("free"), rgb);
  return rgb;
}

}  // namespace

TEST_CASE("a rendered frame is not blank and the same state gives the same bytes") {
  const auto sim = hopper_after(0);
  OffscreenRenderer renderer(task_of(*sim).model(), kSmall);
  const Image first = render(renderer, *sim);
  CHECK(std::set<std::uint8_t>(first.begin(), first.end()).size() > 8);
  CHECK(render(renderer, *sim) == first);
  OffscreenRenderer other(task_of(*sim).model(), kSmall);
  CHECK(render(other, *sim) == first);
  const auto moved = hopper_after(40);
  CHECK(render(renderer, *moved) != first);
  CHECK(render(renderer, *hopper_after(40)) == render(renderer, *moved));
}

TEST_CASE("renderers on concurrent threads give the frames one thread gives; one built on another thread renders") {
  const auto sim = hopper_after(25);
  Image expected;
  {
    OffscreenRenderer renderer(task_of(*sim).model(), kSmall);
    expected = render(renderer, *sim);
  }
  std::vector<Image> got(3);
  std::vector<std::thread> threads;
  for (auto& image : got)
    threads.emplace_back([&image] {
      const auto own = hopper_after(25);
      OffscreenRenderer renderer(task_of(*own).model(), kSmall);
      for (int i = 0; i < 5; ++i) image = render(renderer, *own);
    });
  for (auto& t : threads) t.join();
  for (const Image& image : got) CHECK(image == expected);
  OffscreenRenderer built_here(task_of(*sim).model(), kSmall);
  Image elsewhere;
  std::thread([&] { elsewhere = render(built_here, *sim); }).join();
  CHECK(elsewhere == expected);
}

TEST_CASE("an unknown camera is refused with the model's cameras; a wrong buffer size too") {
  const auto sim = hopper_after(0);
  OffscreenRenderer renderer(task_of(*sim).model(), kSmall);
  try {
    renderer.camera_id("overhead");
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("'overhead'") != std::string::npos);
    CHECK(std::string(e.what()).find("free") != std::string::npos);
  }
  Image small(10);
  CHECK_THROWS_AS(renderer.render(task_of(*sim).data(), -1, small), std::invalid_argument);
  CHECK_THROWS_AS(renderer.render(task_of(*sim).data(), 5, small), std::invalid_argument);
  CHECK_THROWS_AS(OffscreenRenderer(task_of(*sim).model(), RenderSettings{0, 8, 0, 512}), std::invalid_argument);
}

TEST_CASE("MuJoCo's fatal errors become MujocoError, not a process exit") {
  ho2::mujoco::install_error_handler();
  try {
    mju_error("injected by the test");
    FAIL("mju_error returned");
  } catch (const ho2::mujoco::MujocoError& e) {
    CHECK(std::string(e.what()) == "MuJoCo error: injected by the test");
  }
}
