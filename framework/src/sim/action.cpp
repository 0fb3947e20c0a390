#include "ho2/sim/action.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ho2 {

void require_size(std::span<const float> buffer, std::size_t expected, const char* what) {
  if (buffer.size() != expected)
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(expected) + " floats, got " +
                                std::to_string(buffer.size()));
}

void clip_action(std::span<const float> action, std::span<const float> low, std::span<const float> high,
                 std::span<float> out) {
  require_size(action, low.size(), "action");
  require_size(high, low.size(), "action_high");
  require_size(out, low.size(), "clipped action");
  for (std::size_t i = 0; i < low.size(); ++i)
    out[i] = std::isnan(action[i]) ? 0.5f * (low[i] + high[i]) : std::clamp(action[i], low[i], high[i]);
}

bool all_finite(std::span<const float> values) {
  return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

bool all_finite(std::span<const double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

bool physics_blew_up(std::span<const double> positions, std::span<const double> velocities,
                     double max_abs_velocity) {
  if (!all_finite(positions)) return true;
  return !std::all_of(velocities.begin(), velocities.end(),
                      [max_abs_velocity](double v) { return std::abs(v) <= max_abs_velocity; });
}

StepResult blown_up_step(std::span<float> observation, std::span<float> rewards) {
  for (float& v : observation)
    if (!std::isfinite(v)) v = 0.0f;
  std::fill(rewards.begin(), rewards.end(), 0.0f);
  StepResult result;
  result.truncated = true;
  result.blew_up = true;
  return result;
}

}  // namespace ho2
