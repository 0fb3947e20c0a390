// Grasping and stacking work physically: a scripted controller that sees only the
// observation drives the gripper through step(). It turns the wrist to the green
// cube's faces, moves above it, descends, closes and lifts (GRASP must become 1,
// LIFT reach 1, the cube rise), and in a second script also carries the cube onto
// the yellow one, lets go and backs off (PLACE_WIDE, STACK, STACK_AND_LEAVE reach 1).
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"
#include "tasks/stacking.hpp"
#include "mujoco_test_settings.hpp"

namespace {

// Observation layout (README): frame 0 of `proprio`, then `objects`.
constexpr int kWrist = 3;
constexpr int kHandTics = 12;
constexpr int kGrasp = 20;
constexpr int kTcp = 21;
constexpr int kGreen = 99;    // objects group: green position then quaternion
constexpr int kYellow = 106;  // then yellow
constexpr int kRewardGrasp = 1, kRewardLift = 2, kRewardPlaceWide = 3, kRewardStack = 5, kRewardStackAndLeave = 6;
// Approach opening: 70 of 255 tics closed leaves about 6 cm between the pads, 5 mm
// either side of a 5 cm cube, and keeps the fingers clear of the basket walls. Each
// finger's centre is then about 3.5 cm from the TCP.
constexpr double kApproachTics = 70.0;
constexpr double kFingerOffset = 0.035;
constexpr std::array<std::uint64_t, 10> kSeeds = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};

ho2::Settings stacking_settings() {
  return mujoco_settings({"task=stacking"});
}

// A wrist angle that points the fingers at two opposite faces of the green cube: of
// the two such angles within a quarter turn of zero, the one that keeps the fingers
// farther from the basket walls.
double grip_yaw(const std::vector<float>& obs) {
  const double quarter = 0.5 * std::numbers::pi;
  const double yaw = 2.0 * std::atan2(obs[kGreen + 6], obs[kGreen + 3]);
  const double first = yaw - quarter * std::floor((yaw + 0.5 * quarter) / quarter);  // [-pi/4, pi/4)
  const double second = first < 0.0 ? first + quarter : first - quarter;
  // Farthest reach of either finger from the basket centre along x or y.
  const auto finger_reach = [&](double w) {
    const double ux = -std::sin(w) * kFingerOffset, uy = std::cos(w) * kFingerOffset;
    return std::max({std::abs(obs[kGreen] + ux), std::abs(obs[kGreen] - ux), std::abs(obs[kGreen + 1] + uy),
                     std::abs(obs[kGreen + 1] - uy)});
  };
  return finger_reach(first) <= finger_reach(second) ? first : second;
}

float toward(double target, double now, double gain, double limit) {
  return static_cast<float>(std::clamp(gain * (target - now), -limit, limit));
}

// Drives the gripper with proportional velocity commands, one step at a time.
class Script {
 public:
  Script(ho2::Simulator& sim, std::uint64_t seed)
      : sim_(sim),
        obs_(sim.spec().observation_size),
        rewards_(sim.spec().num_tasks()),
        best_(sim.spec().num_tasks()),
        action_(sim.spec().action_size) {
    sim.reset(seed, kRewardLift, obs_);
    yaw_ = grip_yaw(obs_);
  }

  // Steps toward TCP (x, y, z) with the fingers at `tics` (or closing/opening at full
  // speed for tics > 255 / < 0) until within `tol` or `max_steps` ran out.
  bool move(double x, double y, double z, double tics, double tol, int max_steps) {
    for (int t = 0; t < max_steps; ++t) {
      if (std::hypot(x - obs_[kTcp], y - obs_[kTcp + 1], z - obs_[kTcp + 2]) < tol &&
          std::abs(yaw_ - obs_[kWrist]) < 0.02)
        return true;
      action_[0] = toward(x, obs_[kTcp], 10.0, 0.07);
      action_[1] = toward(y, obs_[kTcp + 1], 10.0, 0.07);
      action_[2] = toward(z, obs_[kTcp + 2], 10.0, 0.07);
      action_[3] = toward(yaw_, obs_[kWrist], 10.0, 1.0);
      action_[4] = toward(tics, obs_[kHandTics], 10.0, 255.0);
      if (!step()) return false;
    }
    return false;
  }
  // Holds the TCP still while the fingers move at `speed` tics/s for `steps` steps.
  bool fingers(float speed, int steps) {
    std::fill(action_.begin(), action_.end(), 0.0f);
    action_[4] = speed;
    for (int t = 0; t < steps; ++t)
      if (!step()) return false;
    return true;
  }

  float at(int i) const { return obs_[i]; }
  float reward(int task) const { return rewards_[task]; }
  float best(int task) const { return best_[task]; }
  bool grasped_ever() const { return grasped_ever_; }
  int blow_ups() const { return blow_ups_; }

 private:
  bool step() {
    const ho2::StepResult r = sim_.step(action_, obs_, rewards_);
    blow_ups_ += r.blew_up ? 1 : 0;
    for (std::size_t i = 0; i < best_.size(); ++i) best_[i] = std::max(best_[i], rewards_[i]);
    if (rewards_[kRewardGrasp] == 1.0f && obs_[kGrasp] == 1.0f) grasped_ever_ = true;
    return !(r.terminated || r.truncated);
  }

  ho2::Simulator& sim_;
  std::vector<float> obs_, rewards_, best_, action_;
  double yaw_ = 0.0;
  bool grasped_ever_ = false;
  int blow_ups_ = 0;
};

// Above the green cube, down to its centre, close, lift the TCP to `lift_z`.
void pick_green(Script& s, double lift_z) {
  REQUIRE(s.move(s.at(kGreen), s.at(kGreen + 1), 0.12, kApproachTics, 0.003, 200));
  REQUIRE(s.move(s.at(kGreen), s.at(kGreen + 1), s.at(kGreen + 2), kApproachTics, 0.003, 100));
  REQUIRE(s.fingers(255.0f, 25));
  s.move(s.at(kTcp), s.at(kTcp + 1), lift_z, 255.0 + 1.0, 0.003, 100);
}

}  // namespace

TEST_CASE("a scripted grasp-and-lift of the green cube succeeds through step()") {
  auto sim = ho2::mujoco::make_stacking(stacking_settings());
  for (std::uint64_t seed : kSeeds) {
    CAPTURE(seed);
    Script s(*sim, seed);
    const double start_height = s.at(kGreen + 2);
    pick_green(s, 0.24);
    CHECK(s.blow_ups() == 0);
    CHECK(s.grasped_ever());
    CHECK(s.reward(kRewardGrasp) == 1.0f);
    CHECK(s.best(kRewardLift) == 1.0f);
    CHECK(s.at(kGreen + 2) > start_height + 0.10);
  }
}

TEST_CASE("a scripted stack of green on yellow earns PLACE_WIDE, STACK and STACK_AND_LEAVE") {
  auto sim = ho2::mujoco::make_stacking(stacking_settings());
  for (std::uint64_t seed : kSeeds) {
    CAPTURE(seed);
    Script s(*sim, seed);
    pick_green(s, 0.16);
    REQUIRE(s.reward(kRewardGrasp) == 1.0f);
    // Carry the cube's centre to 6 mm above its stacked place and let go.
    const double held_below_tcp = s.at(kTcp + 2) - s.at(kGreen + 2);
    const double drop_z = s.at(kYellow + 2) + 0.05 + 0.006 + held_below_tcp;
    REQUIRE(s.move(s.at(kYellow), s.at(kYellow + 1), 0.16, 256.0, 0.003, 200));
    REQUIRE(s.move(s.at(kYellow), s.at(kYellow + 1), drop_z, 256.0, 0.003, 100));
    REQUIRE(s.fingers(-255.0f, 10));
    CHECK(s.reward(kRewardGrasp) == 0.0f);
    CHECK(s.reward(kRewardStack) == 1.0f);
    // Back off to 10 cm above the green cube.
    s.move(s.at(kTcp), s.at(kTcp + 1), s.at(kGreen + 2) + 0.10, 0.0, 0.002, 100);
    CHECK(s.blow_ups() == 0);
    CHECK(s.best(kRewardPlaceWide) == 1.0f);
    CHECK(s.reward(kRewardStack) == 1.0f);
    CHECK(s.reward(kRewardStackAndLeave) == 1.0f);
  }
}
