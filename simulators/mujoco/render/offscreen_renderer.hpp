#pragma once
// Images of a MuJoCo model's state from its cameras, rendered offscreen through EGL
// (render/egl_context.hpp). The renderer keeps its own copy of the model whose visual
// settings it sets: the offscreen buffer's size, multisampling and the shadow map,
// the options that dominate the CPU cost of software rendering.
#include <mujoco/mujoco.h>

#include <cstdint>
#include <span>
#include <string>

#include "render/egl_context.hpp"

namespace ho2::mujoco {

struct RenderSettings {
  int width = 64;
  int height = 64;
  int multisamples = 0;     // MSAA samples of the offscreen buffer (MuJoCo's default: 4)
  int shadow_size = 1024;   // shadow map texture size (MuJoCo's default: 4096)
};

class OffscreenRenderer {
 public:
  // Throws std::runtime_error when no GL context can be made (the message names the
  // missing packages) or MujocoError when MuJoCo refuses the context.
  OffscreenRenderer(const mjModel& model, RenderSettings settings);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // The id of the fixed camera `name`, or -1 for "free" (MuJoCo's default view of the
  // whole model); throws std::invalid_argument naming the model's cameras otherwise.
  int camera_id(const std::string& name) const;
  // Renders `data` (a state of the model this renderer was made from) from camera
  // `camera` into `rgb`: height x width x 3 bytes, the top image row first.
  void render(const mjData& data, int camera, std::span<std::uint8_t> rgb);

  const RenderSettings& settings() const { return settings_; }

 private:
  RenderSettings settings_;
  EglContext egl_;
  mjModel* model_ = nullptr;
  mjvScene scene_;
  mjvOption option_;
  mjrContext context_;
  std::span<std::uint8_t>::size_type row_bytes_;
};

}  // namespace ho2::mujoco
