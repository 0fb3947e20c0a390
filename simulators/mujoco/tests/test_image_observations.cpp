// Camera images in the observation (image_cameras): one image group per camera
// after the float groups, the simulator conformance suite passes with them (its
// bit-wise determinism checks compare the images too), an unknown camera is refused
// with the model's camera names, and the images show the state.
#include <doctest/doctest.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ho2/conformance.hpp"
#include "ho2/plugin_ptr.hpp"
#include "mujoco_simulator.hpp"
#include "mujoco_test_settings.hpp"

namespace {

std::unique_ptr<ho2::Simulator> goto_ball(std::vector<std::string> extra) {
  extra.insert(extra.begin(), {"task=goto_targets", "body=ball", "room_half_size=2.0", "min_spacing=1.0", "wall_margin=0.3"});
  return std::make_unique<ho2::mujoco::MujocoSimulator>(mujoco_settings(extra));
}

const std::vector<std::string> kTopCamera = {"image_cameras=[\"top\"]", "image_width=16", "image_height=12"};

}  // namespace

TEST_CASE("image_cameras adds one uint8 image group per camera after the float groups") {
  const auto sim = goto_ball({"image_cameras=[\"top\", \"free\"]", "image_width=16", "image_height=12"});
  const ho2::EnvSpec& spec = sim->spec();
  REQUIRE(spec.images.size() == 2);
  CHECK(spec.images[0].name == "top");
  CHECK(spec.images[0].bytes() == 16 * 12 * 3);
  CHECK(spec.images[1].offset == 16 * 12 * 3);
  CHECK(spec.images[1].input_offset == spec.observation_size + 16 * 12 * 3);
  CHECK(spec.image_bytes == 2 * 16 * 12 * 3);
  CHECK(goto_ball({})->spec().images.empty());
}

TEST_CASE("the simulator conformance suite passes with camera images") {
  ho2::SimulatorConformanceOptions options;
  options.random_steps = 600;
  options.determinism_steps = 100;
  const ho2::ConformanceReport report =
      ho2::check_simulator([] { return ho2::make_local<ho2::Simulator>(goto_ball(kTopCamera).release()); }, options);
  for (const auto& check : report.checks) {
    INFO(check.name << ": " << check.detail);
    CHECK(check.passed);
  }
  CHECK(report.passed());
}

TEST_CASE("the top camera sees the targets move between episodes; an unknown camera is refused") {
  const auto sim = goto_ball(kTopCamera);
  std::vector<float> obs(static_cast<std::size_t>(sim->spec().observation_size));
  std::vector<std::uint8_t> first(static_cast<std::size_t>(sim->spec().image_bytes)), second(first.size());
  sim->reset(1, 0, obs);
  sim->observe_images(first);
  sim->reset(2, 0, obs);
  sim->observe_images(second);
  CHECK(first != second);
  sim->reset(1, 0, obs);
  sim->observe_images(second);
  CHECK(first == second);
  try {
    goto_ball({"image_cameras=[\"ceiling\"]"});
    FAIL("an unknown camera was accepted");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("no camera 'ceiling'") != std::string::npos);
    CHECK(what.find("top") != std::string::npos);
  }
}
