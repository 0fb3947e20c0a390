#include "mujoco_task.hpp"

#include <algorithm>
#include <stdexcept>

#include "ho2/sim/action.hpp"
#include "model_cache.hpp"
#include "mujoco_errors.hpp"

namespace ho2::mujoco {
namespace {

// Warnings MuJoCo raises when the state became invalid (it then resets mjData by
// itself, so the counters, not the state, tell that it happened).
constexpr int kInstabilityWarnings[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_BADCTRL};

int instability_warning_count(const mjData& d) {
  int n = 0;
  for (int w : kInstabilityWarnings) n += d.warning[w].number;
  return n;
}

}  // namespace

MujocoTask::MujocoTask(const Settings& settings, MujocoTaskOptions options)
    : model_(shared_model(resolve_model_path(settings, options.model_file))),
      image_cameras_(settings.get_string_list("image_cameras")),
      image_settings_{static_cast<int>(settings.get_int("image_width")), static_cast<int>(settings.get_int("image_height")),
                      static_cast<int>(settings.get_int("image_multisamples")),
                      static_cast<int>(settings.get_int("image_shadow_size"))},
      options_(std::move(options)) {
  if (options_.frame_skip < 1 || options_.max_episode_steps < 1)
    throw std::invalid_argument("mujoco: frame_skip and max_episode_steps must be positive");
  install_error_handler();
  data_.reset(mj_makeData(model_.get()));
  if (!data_) throw std::runtime_error("mujoco: cannot allocate mjData for " + options_.model_file);
  valid_qpos_.resize(model_->nq);
  valid_qvel_.resize(model_->nv);
  valid_act_.resize(model_->na);
  const std::vector<std::string> known = cameras();
  for (const std::string& camera : image_cameras_) {
    const auto it = std::find(known.begin(), known.end(), camera);
    if (it == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw std::invalid_argument("mujoco: image_cameras: no camera '" + camera + "' in " + options_.model_file +
                                  " (its cameras: " + list + ")");
    }
    image_camera_ids_.push_back(static_cast<int>(it - known.begin()) - 1);  // "free" is -1
  }
}

MujocoTask::~MujocoTask() = default;

std::vector<std::string> MujocoTask::cameras() const {
  std::vector<std::string> names = {"free"};
  for (int c = 0; c < model_->ncam; ++c) names.emplace_back(mj_id2name(model_.get(), mjOBJ_CAMERA, c));
  return names;
}

void MujocoTask::render(const std::string& camera, int width, int height, std::span<std::uint8_t> rgb) {
  if (!renderer_ || renderer_->settings().width != width || renderer_->settings().height != height)
    renderer_ = std::make_unique<OffscreenRenderer>(*model_, RenderSettings{width, height});
  renderer_->render(*data_, renderer_->camera_id(camera), rgb);
}

void MujocoTask::observe_images(std::span<std::uint8_t> pixels) {
  if (pixels.size() != static_cast<std::size_t>(spec_.image_bytes))
    throw std::invalid_argument("mujoco: an image buffer of " + std::to_string(pixels.size()) + " bytes, the task's images take " +
                                std::to_string(spec_.image_bytes));
  if (image_cameras_.empty()) return;
  if (!image_renderer_) image_renderer_ = std::make_unique<OffscreenRenderer>(*model_, image_settings_);
  for (std::size_t i = 0; i < image_cameras_.size(); ++i) {
    const ImageGroup& g = spec_.images[i];
    image_renderer_->render(*data_, image_camera_ids_[i], pixels.subspan(g.offset, g.bytes()));
  }
}

void MujocoTask::set_spec(EnvSpec spec) {
  if (spec.action_low.empty() && spec.action_high.empty()) {
    if (spec.action_size != model_->nu)
      throw std::logic_error("mujoco: action_size differs from the actuator count; give action bounds");
    for (int i = 0; i < model_->nu; ++i) {
      const bool limited = model_->actuator_ctrllimited[i] != 0;
      spec.action_low.push_back(limited ? static_cast<float>(model_->actuator_ctrlrange[2 * i]) : -1.0f);
      spec.action_high.push_back(limited ? static_cast<float>(model_->actuator_ctrlrange[2 * i + 1]) : 1.0f);
    }
  }
  if (static_cast<int>(spec.action_low.size()) != spec.action_size ||
      static_cast<int>(spec.action_high.size()) != spec.action_size)
    throw std::logic_error("mujoco: action bounds must have action_size entries");
  spec.max_episode_steps = options_.max_episode_steps;
  spec.control_dt = control_dt();
  for (const std::string& camera : image_cameras_) spec.add_image(camera, image_settings_.height, image_settings_.width);
  spec_ = std::move(spec);
  clipped_action_.assign(spec_.action_size, 0.0f);
}

void MujocoTask::write_action(std::span<const float> clipped) {
  for (int i = 0; i < model_->nu; ++i) data_->ctrl[i] = clipped[i];
}

void MujocoTask::reset(std::uint64_t seed, int task, std::span<float> observation) {
  if (task < 0 || task >= spec_.num_tasks())
    throw std::invalid_argument("mujoco: task index " + std::to_string(task) + " out of range");
  require_size(observation, spec_.observation_size, "observation");
  active_task_ = task;
  steps_ = 0;
  episode_over_ = false;
  rng_ = Rng(seed);
  mj_resetData(model_.get(), data_.get());
  start_episode(rng_);
  mj_forward(model_.get(), data_.get());
  warnings_at_start_ = instability_warning_count(*data_);
  save_valid_state();
  write_observation(observation);
}

StepResult MujocoTask::step(std::span<const float> action, std::span<float> observation,
                            std::span<float> rewards) {
  clip_action(action, spec_.action_low, spec_.action_high, clipped_action_);
  require_size(observation, spec_.observation_size, "observation");
  require_size(rewards, spec_.num_tasks(), "rewards");
  if (episode_over_) throw std::logic_error("mujoco: step after the episode ended; call reset first");
  write_action(clipped_action_);

  bool blew_up = false;
  for (int k = 0; k < options_.frame_skip && !blew_up; ++k) {
    const mjtNum time_before = data_->time;
    // step2 then step1 (not mj_step): the position and velocity sensors then
    // describe the state the step ends in. mj_step2 cannot run RK4 (it falls back to
    // Euler), so RK4 models (the Gym bodies) take mj_step; their sensors describe the
    // state the last physics step started from.
    if (model_->opt.integrator == mjINT_RK4) {
      mj_step(model_.get(), data_.get());
    } else {
      mj_step2(model_.get(), data_.get());
      mj_step1(model_.get(), data_.get());
    }
    blew_up = physics_invalid(time_before);
  }
  StepResult result;
  if (!blew_up) {
    write_observation(observation);
    const TaskOutcome outcome = evaluate(rewards);
    blew_up = !all_finite(observation) || !all_finite(rewards);
    result.terminated = outcome.terminated;
    result.success = outcome.success;
  }
  if (blew_up) {
    // Report the last valid state: the caller sees a meaningful, finite observation.
    restore_valid_state();
    write_observation(observation);
    episode_over_ = true;
    return blown_up_step(observation, rewards);
  }
  save_valid_state();
  ++steps_;
  result.truncated = !result.terminated && steps_ >= options_.max_episode_steps;
  episode_over_ = result.terminated || result.truncated;
  return result;
}

bool MujocoTask::physics_invalid(mjtNum time_before) const {
  // MuJoCo resets mjData itself on a bad qacc: time going back shows it too.
  if (instability_warning_count(*data_) != warnings_at_start_ || data_->time <= time_before) return true;
  if (!all_finite(std::span<const double>(data_->qacc, model_->nv))) return true;
  return physics_blew_up(std::span<const double>(data_->qpos, model_->nq),
                         std::span<const double>(data_->qvel, model_->nv), options_.max_speed);
}

void MujocoTask::save_valid_state() {
  std::copy_n(data_->qpos, model_->nq, valid_qpos_.begin());
  std::copy_n(data_->qvel, model_->nv, valid_qvel_.begin());
  std::copy_n(data_->act, model_->na, valid_act_.begin());
}

void MujocoTask::restore_valid_state() {
  std::copy(valid_qpos_.begin(), valid_qpos_.end(), data_->qpos);
  std::copy(valid_qvel_.begin(), valid_qvel_.end(), data_->qvel);
  std::copy(valid_act_.begin(), valid_act_.end(), data_->act);
  mj_forward(model_.get(), data_.get());
}

}  // namespace ho2::mujoco
