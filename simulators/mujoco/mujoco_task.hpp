#pragma once
// Base of every MuJoCo task: owns one mjData over the task's shared mjModel and
// runs the parts of the Simulator contract that do not depend on the task —
// action size check and clipping, frame skip, blow-up detection, time limit.
//
// A task derives from MujocoTask, builds its EnvSpec in its constructor (call
// set_spec) and implements the three hooks:
//   start_episode     place the bodies for a new episode (after mj_resetData;
//                     mj_forward runs afterwards),
//   write_observation fill the caller's observation span from the current state,
//   evaluate          fill the reward of every task and say whether the active
//                     task ended (terminated) and whether it was solved.
// write_action may be overridden when actions do not map 1:1 onto mjData::ctrl.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "ho2/rng.hpp"
#include "ho2/settings.hpp"
#include "ho2/simulator.hpp"
#include "render/offscreen_renderer.hpp"

namespace ho2::mujoco {

struct MujocoTaskOptions {
  std::string model_file;     // relative to the models directory (see resolve_model_path)
  int frame_skip = 1;         // physics steps (model timestep) per control step
  int max_episode_steps = 0;  // control steps; reaching it truncates
  double max_speed = 1e3;     // any |qvel| above this (m/s or rad/s) counts as a blow-up
};

struct TaskOutcome {
  bool terminated = false;  // the active task ended (failure or success)
  bool success = false;     // the active task is solved at this step
};

class MujocoTask : public Simulator {
 public:
  ~MujocoTask() override;
  MujocoTask(const MujocoTask&) = delete;
  MujocoTask& operator=(const MujocoTask&) = delete;

  const EnvSpec& spec() const final { return spec_; }
  void reset(std::uint64_t seed, int task, std::span<float> observation) final;
  StepResult step(std::span<const float> action, std::span<float> observation,
                  std::span<float> rewards) final;
  // "free" (MuJoCo's default view of the whole model), then the model's cameras.
  std::vector<std::string> cameras() const final;
  // Through an OffscreenRenderer made on first use for this size (and kept).
  void render(const std::string& camera, int width, int height, std::span<std::uint8_t> rgb) final;
  // The cameras of the image_cameras setting, each into its image group, through an
  // OffscreenRenderer of its own (image_width x image_height, image_multisamples,
  // image_shadow_size) made on first use.
  void observe_images(std::span<std::uint8_t> pixels) final;

  const mjModel& model() const { return *model_; }
  const mjData& data() const { return *data_; }

 protected:
  MujocoTask(const Settings& settings, MujocoTaskOptions options);

  // Fixes the spec; max_episode_steps and control_dt are filled in from the options
  // and the model, the image groups from the image settings. Action bounds default
  // to the actuators' ctrlrange when empty.
  void set_spec(EnvSpec spec);

  virtual void start_episode(Rng& rng) = 0;
  virtual void write_observation(std::span<float> observation) const = 0;
  virtual TaskOutcome evaluate(std::span<float> rewards) const = 0;
  // Writes the clipped action into mjData::ctrl (default: one actuator per entry).
  virtual void write_action(std::span<const float> clipped);

  mjData& mutable_data() { return *data_; }
  int active_task() const { return active_task_; }
  // Simulated seconds per control step.
  double control_dt() const { return model_->opt.timestep * options_.frame_skip; }

 private:
  bool physics_invalid(mjtNum time_before) const;
  void save_valid_state();
  void restore_valid_state();

  std::shared_ptr<const mjModel> model_;
  // Freed by the deleter also when a check in the constructor throws after mj_makeData.
  struct DataDeleter {
    void operator()(mjData* data) const { mj_deleteData(data); }
  };
  std::unique_ptr<mjData, DataDeleter> data_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  std::vector<std::string> image_cameras_;
  std::vector<int> image_camera_ids_;
  RenderSettings image_settings_;
  std::unique_ptr<OffscreenRenderer> image_renderer_;
  MujocoTaskOptions options_;
  EnvSpec spec_;
  Rng rng_;
  std::vector<float> clipped_action_;
  // Last state known to be valid; a blow-up reports its observation, so every
  // value the caller sees is finite.
  std::vector<mjtNum> valid_qpos_, valid_qvel_, valid_act_;
  int warnings_at_start_ = 0;
  int active_task_ = 0;
  int steps_ = 0;
  bool episode_over_ = true;
};

}  // namespace ho2::mujoco
