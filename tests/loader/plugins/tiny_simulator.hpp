#pragma once
// A one-dimensional simulator used only by the loader tests.
#include <algorithm>
#include <stdexcept>

#include "ho2/simulator.hpp"
#include "ho2/settings.hpp"

class TinySimulator : public ho2::Simulator {
 public:
  explicit TinySimulator(const ho2::Settings& s) {
    spec_.groups = {{"proprio", 0, 1}};
    spec_.observation_size = 1;
    spec_.action_size = 1;
    spec_.action_low = {-1.f};
    spec_.action_high = {1.f};
    spec_.task_names = {"reach"};
    spec_.max_episode_steps = static_cast<int>(s.get_int("steps"));
    spec_.control_dt = 0.1;
  }
  const ho2::EnvSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed, int, std::span<float> obs) override {
    x_ = static_cast<float>(seed % 7) * 0.1f;
    t_ = 0;
    obs[0] = x_;
  }
  ho2::StepResult step(std::span<const float> a, std::span<float> obs, std::span<float> rewards) override {
    if (a.size() != 1) throw std::invalid_argument("TinySimulator: action size must be 1");
    x_ += 0.1f * std::clamp(a[0], -1.f, 1.f);
    obs[0] = x_;
    rewards[0] = -std::abs(x_);
    ho2::StepResult r;
    r.truncated = ++t_ >= spec_.max_episode_steps;
    return r;
  }

 private:
  ho2::EnvSpec spec_;
  float x_ = 0;
  int t_ = 0;
};

constexpr ho2::SettingSpec kTinySettings[] = {
    {"steps", ho2::SettingType::Int, "10", 1, 1000, "episode length", nullptr},
    {"mode", ho2::SettingType::String, "\"fast\"", 0, 0, "a string with choices", "fast|slow"},
    {"gain", ho2::SettingType::Float, "0.5", 0, 1, "a bounded float", nullptr},
    {"sizes", ho2::SettingType::IntList, "[4, 4]", 1, 64, "a bounded int list", nullptr},
    {"target", ho2::SettingType::Float, nullptr, 0, 0, "a required float", nullptr},
};
