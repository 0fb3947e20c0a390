#pragma once
// A one-dimensional simulator used only by the loader tests.
#include <stdexcept>

#include "../../support/line_world.hpp"
#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"

class TinySimulator : public ho2::Simulator {
 public:
  explicit TinySimulator(const ho2::Settings& s) : spec_(ho2_test::line_world_spec(static_cast<int>(s.get_int("steps")))) {}
  const ho2::EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed, int, std::span<float> obs) override { obs[0] = world_.reset(seed); }
  ho2::StepResult step(std::span<const float> a, std::span<float> obs, std::span<float> rewards) override {
    if (a.size() != 1) throw std::invalid_argument("TinySimulator: action size must be 1");
    ho2::StepResult r;
    r.truncated = world_.move(a[0], spec_.max_episode_steps);
    obs[0] = world_.x;
    rewards[0] = world_.reward();
    return r;
  }

 private:
  ho2::EnvSpec spec_;
  ho2_test::LineWorld world_;
};

constexpr ho2::SettingSpec kTinySettings[] = {
    {"steps", ho2::SettingType::Int, "10", 1, 1000, "episode length", nullptr},
    {"mode", ho2::SettingType::String, "\"fast\"", 0, 0, "a string with choices", "fast|slow"},
    {"gain", ho2::SettingType::Float, "0.5", 0, 1, "a bounded float", nullptr},
    {"sizes", ho2::SettingType::IntList, "[4, 4]", 1, 64, "a bounded int list", nullptr},
    {"target", ho2::SettingType::Float, nullptr, 0, 0, "a required float", nullptr},
};
