// Camera images in the observation (image_cameras): one image group per camera
// after the float groups, the simulator conformance suite passes with them (its
// bit-wise determinism checks compare the images too), an unknown camera is refused
// with the model's camera names, and the images show the state (the ball's "ego"
// camera shows each target where the float `targets` group puts it).
#include <doctest/doctest.h>

#include <cmath>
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

namespace {

struct Centroid {
  double u = 0, v = 0;  // column (left to right) and row (top to bottom), pixel centres
  int pixels = 0;
};

// The pixels of the red target (target_0 blended over the floor: red well above green
// and blue) and their centroid.
Centroid red_pixels(const std::vector<std::uint8_t>& rgb, int width, int height) {
  Centroid c;
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col) {
      const std::uint8_t* p = &rgb[static_cast<std::size_t>(3 * (row * width + col))];
      if (p[0] <= p[1] + 40 || p[0] <= p[2] + 40) continue;
      c.u += col + 0.5;
      c.v += row + 0.5;
      ++c.pixels;
    }
  if (c.pixels > 0) c.u /= c.pixels, c.v /= c.pixels;
  return c;
}

}  // namespace

TEST_CASE("the ego camera shows a target where the egocentric targets group puts it") {
  constexpr int kSize = 32;
  // goto_ball.xml: the camera hangs 4 m above the torso (the ball's centre, 0.25 m up)
  // with a 90 degree field of view, image up = forward, image right = the ball's right.
  constexpr double kPixelsPerMetre = kSize / (2.0 * (4.0 + 0.25));
  const std::string size = std::to_string(kSize);
  const auto sim = goto_ball({"image_cameras=[\"ego\"]", "image_width=" + size, "image_height=" + size});
  const ho2::EnvSpec& spec = sim->spec();
  std::vector<float> obs(static_cast<std::size_t>(spec.observation_size));
  std::vector<std::uint8_t> image(static_cast<std::size_t>(spec.image_bytes));
  REQUIRE(spec.group("targets") != nullptr);
  const int targets = spec.group("targets")->offset;  // 3 x (forward, left, up); target_0 first
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    sim->reset(seed, 0, obs);
    sim->observe_images(image);
    const double forward = obs[static_cast<std::size_t>(targets)];
    const double left = obs[static_cast<std::size_t>(targets + 1)];
    // Only targets wholly inside the view (half a metre of square plus a margin).
    if (std::abs(forward) > 3.0 || std::abs(left) > 3.0) continue;
    const Centroid red = red_pixels(image, kSize, kSize);
    INFO("seed " << seed << ": target at forward " << forward << ", left " << left << "; " << red.pixels
                 << " red pixels around column " << red.u << ", row " << red.v);
    REQUIRE(red.pixels >= 9);
    CHECK(std::abs((kSize / 2.0 - red.v) / kPixelsPerMetre - forward) < 0.4);
    CHECK(std::abs((kSize / 2.0 - red.u) / kPixelsPerMetre - left) < 0.4);
    ++checked;
  }
  CHECK(checked >= 5);
}
