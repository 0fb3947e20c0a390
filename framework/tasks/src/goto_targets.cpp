#include "ho2/tasks/goto_targets.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "ho2/rng.hpp"

namespace ho2 {
namespace {

constexpr int kMaxDrawsPerPoint = 1000;

double distance(const PlanarPoint& a, const PlanarPoint& b) { return std::hypot(a.x - b.x, a.y - b.y); }

void require_span(std::size_t actual, int expected, const char* what) {
  if (actual != static_cast<std::size_t>(expected))
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(expected) + " floats, got " +
                                std::to_string(actual));
}

void require_task(int task) {
  if (task < 0 || task >= kGotoNumTargets)
    throw std::invalid_argument("goto_targets: task index " + std::to_string(task) + " is not in [0, 3)");
}

}  // namespace

void validate_goto_targets_settings(const GotoTargetsSettings& s) {
  auto fail = [](const std::string& why) { throw std::invalid_argument("goto_targets settings: " + why); };
  if (!(s.target_half_size > 0.0)) fail("target_half_size must be positive");
  if (!(s.wall_margin >= 0.0)) fail("wall_margin must be non-negative");
  if (!(s.room_half_size > s.wall_margin)) fail("room_half_size must exceed wall_margin");
  if (!(s.min_spacing > std::numbers::sqrt2 * s.target_half_size))
    fail("min_spacing must exceed sqrt(2) * target_half_size so the spawn point lies outside every target square");
  const double side = 2.0 * (s.room_half_size - s.wall_margin);
  if (!(s.min_spacing <= 0.3 * side))
    fail("min_spacing must be at most 0.3 * 2 * (room_half_size - wall_margin) = " + std::to_string(0.3 * side) +
         " so that 3 targets and the spawn point fit");
}

GotoTargetsSettings goto_targets_settings_from(const Settings& settings) {
  GotoTargetsSettings s;
  s.room_half_size = settings.get_float("room_half_size");
  s.target_half_size = settings.get_float("target_half_size");
  s.min_spacing = settings.get_float("min_spacing");
  s.wall_margin = settings.get_float("wall_margin");
  validate_goto_targets_settings(s);
  return s;
}

GotoTargetsLayout sample_goto_targets_layout(const GotoTargetsSettings& settings, Rng& rng) {
  const double half = settings.room_half_size - settings.wall_margin;
  std::array<PlanarPoint, kGotoNumTargets + 1> points{};  // spawn, then the targets
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool placed = false;
    for (int draw = 0; draw < kMaxDrawsPerPoint && !placed; ++draw) {
      const PlanarPoint candidate{(2.0 * rng.uniform() - 1.0) * half, (2.0 * rng.uniform() - 1.0) * half};
      placed = true;
      for (std::size_t j = 0; j < i; ++j)
        if (distance(candidate, points[j]) < settings.min_spacing) placed = false;
      if (placed) points[i] = candidate;
    }
    if (!placed) throw std::logic_error("sample_goto_targets_layout: no free spot found; were the settings validated?");
  }
  GotoTargetsLayout layout;
  layout.spawn = points[0];
  for (int i = 0; i < kGotoNumTargets; ++i) layout.targets[i] = points[i + 1];
  layout.spawn_yaw = (2.0 * rng.uniform() - 1.0) * std::numbers::pi;
  return layout;
}

void write_egocentric_targets(const GotoTargetsLayout& layout, const std::array<double, 3>& body_position,
                              double yaw, std::span<float> out) {
  require_span(out.size(), kGotoTargetsObsSize, "write_egocentric_targets");
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  for (int i = 0; i < kGotoNumTargets; ++i) {
    const double dx = layout.targets[i].x - body_position[0];
    const double dy = layout.targets[i].y - body_position[1];
    out[3 * i + 0] = static_cast<float>(c * dx + s * dy);   // forward
    out[3 * i + 1] = static_cast<float>(-s * dx + c * dy);  // left
    out[3 * i + 2] = static_cast<float>(-body_position[2]);  // up: targets lie on the floor
  }
}

void write_task_one_hot(int task, std::span<float> out) {
  require_span(out.size(), kGotoTaskObsSize, "write_task_one_hot");
  require_task(task);
  for (int i = 0; i < kGotoTaskObsSize; ++i) out[i] = i == task ? 1.0f : 0.0f;
}

bool inside_target_square(const PlanarPoint& target, double half_size, const PlanarPoint& point) {
  return std::abs(point.x - target.x) <= half_size && std::abs(point.y - target.y) <= half_size;
}

bool write_goto_rewards(const GotoTargetsLayout& layout, double target_half_size,
                        std::span<const PlanarPoint> body_points, int active_task, std::span<float> rewards) {
  require_span(rewards.size(), kGotoNumTargets, "write_goto_rewards");
  require_task(active_task);
  for (int i = 0; i < kGotoNumTargets; ++i) {
    bool reached = false;
    for (const auto& p : body_points) reached = reached || inside_target_square(layout.targets[i], target_half_size, p);
    rewards[i] = reached ? kGotoArrivalReward : 0.0f;
  }
  return rewards[active_task] > 0.0f;
}

void set_goto_targets_layout(EnvSpec& spec, int proprio_size) {
  if (proprio_size < 0) throw std::invalid_argument("set_goto_targets_layout: negative proprio_size");
  spec.groups = {{"proprio", 0, proprio_size},
                 {"targets", proprio_size, kGotoTargetsObsSize},
                 {"task", proprio_size + kGotoTargetsObsSize, kGotoTaskObsSize}};
  spec.observation_size = proprio_size + kGotoTargetsObsSize + kGotoTaskObsSize;
  spec.task_names = {"target_0", "target_1", "target_2"};
}

}  // namespace ho2
