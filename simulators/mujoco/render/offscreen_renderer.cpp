#include "render/offscreen_renderer.hpp"

#include <algorithm>
#include <stdexcept>

#include "mujoco_errors.hpp"

namespace ho2::mujoco {

OffscreenRenderer::OffscreenRenderer(const mjModel& model, RenderSettings settings)
    : settings_(settings), row_bytes_(static_cast<std::size_t>(settings.width) * 3) {
  if (settings.width < 1 || settings.height < 1 || settings.multisamples < 0 || settings.shadow_size < 1)
    throw std::invalid_argument("offscreen rendering: width, height and shadow size must be positive");
  install_error_handler();
  model_ = mj_copyModel(nullptr, &model);
  model_->vis.global.offwidth = settings.width;
  model_->vis.global.offheight = settings.height;
  model_->vis.quality.offsamples = settings.multisamples;
  model_->vis.quality.shadowsize = settings.shadow_size;
  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  const EglContext::Binding current(egl_);
  try {
    mjv_makeScene(model_, &scene_, 1000);
    mjr_makeContext(model_, &context_, mjFONTSCALE_50);
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  } catch (...) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    mj_deleteModel(model_);
    throw;
  }
}

OffscreenRenderer::~OffscreenRenderer() {
  {
    const EglContext::Binding current(egl_);
    mjr_freeContext(&context_);
  }
  mjv_freeScene(&scene_);
  mj_deleteModel(model_);
}

int OffscreenRenderer::camera_id(const std::string& name) const {
  if (name == "free") return -1;
  const int id = mj_name2id(model_, mjOBJ_CAMERA, name.c_str());
  if (id >= 0) return id;
  std::string known = "free";
  for (int c = 0; c < model_->ncam; ++c) known += std::string(", ") + mj_id2name(model_, mjOBJ_CAMERA, c);
  throw std::invalid_argument("no camera '" + name + "' in the model (its cameras: " + known + ")");
}

void OffscreenRenderer::render(const mjData& data, int camera, std::span<std::uint8_t> rgb) {
  if (rgb.size() != row_bytes_ * static_cast<std::size_t>(settings_.height))
    throw std::invalid_argument("offscreen rendering: the image buffer must hold height x width x 3 bytes");
  if (camera < -1 || camera >= model_->ncam) throw std::invalid_argument("offscreen rendering: camera id out of range");
  mjvCamera view;
  mjv_defaultCamera(&view);
  if (camera >= 0) {
    view.type = mjCAMERA_FIXED;
    view.fixedcamid = camera;
  } else {
    mjv_defaultFreeCamera(model_, &view);
  }
  const EglContext::Binding current(egl_);
  // mjv_updateScene takes mjData* but only reads the state it draws.
  mjv_updateScene(model_, const_cast<mjData*>(&data), &option_, nullptr, &view, mjCAT_ALL, &scene_);
  const mjrRect viewport = {0, 0, settings_.width, settings_.height};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(rgb.data(), nullptr, viewport, &context_);
  // OpenGL's rows run bottom-up.
  for (int top = 0, bottom = settings_.height - 1; top < bottom; ++top, --bottom) {
    auto a = rgb.begin() + static_cast<std::ptrdiff_t>(row_bytes_ * static_cast<std::size_t>(top));
    auto b = rgb.begin() + static_cast<std::ptrdiff_t>(row_bytes_ * static_cast<std::size_t>(bottom));
    std::swap_ranges(a, a + static_cast<std::ptrdiff_t>(row_bytes_), b);
  }
}

}  // namespace ho2::mujoco
