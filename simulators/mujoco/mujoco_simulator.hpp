#pragma once
// The class the plugin registers: it builds the task the `task` setting names and
// forwards the Simulator interface to it.
#include <memory>

#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"
#include "task_table.hpp"

namespace ho2::mujoco {

class MujocoSimulator final : public Simulator {
 public:
  explicit MujocoSimulator(const Settings& settings) : task_(make_task(settings)) {}

  const EnvSpec& spec() const override { return task_->spec(); }
  void reset(std::uint64_t seed, int task, std::span<float> observation) override {
    task_->reset(seed, task, observation);
  }
  StepResult step(std::span<const float> action, std::span<float> observation,
                  std::span<float> rewards) override {
    return task_->step(action, observation, rewards);
  }
  void observe_images(std::span<std::uint8_t> pixels) override { task_->observe_images(pixels); }
  std::vector<std::string> cameras() const override { return task_->cameras(); }
  void render(const std::string& camera, int width, int height, std::span<std::uint8_t> rgb) override {
    task_->render(camera, width, height, rgb);
  }

 private:
  std::unique_ptr<Simulator> task_;
};

}  // namespace ho2::mujoco
