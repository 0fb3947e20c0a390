#include "ball_in_cup_rewards.hpp"

#include <cmath>

namespace ho2::mujoco {

double ball_in_cup_catch(const CupFramePoint& b) {
  const double radial = std::hypot(b[0], b[1]);
  return (kCupHeight > b[2] && b[2] > 0.0 && radial < kCupRadius) ? 1.0 : 0.0;
}

double ball_above_base(const CupFramePoint& b) { return b[2] > 0.0 ? 1.0 : 0.0; }

double ball_above_rim(const CupFramePoint& b) { return b[2] > kCupHeight ? 1.0 : 0.0; }

double ball_near_max(const CupFramePoint& b) { return b[2] > kBallNearMaxHeight ? 1.0 : 0.0; }

double ball_near_rim(const CupFramePoint& b) {
  const double distance = std::sqrt(b[0] * b[0] + b[1] * b[1] + (b[2] - kCupHeight) * (b[2] - kCupHeight));
  // Eq. 10's shaping with r = 0.5: tanh^2 reaches 0.95 at distance r.
  const double t = std::tanh(std::atanh(std::sqrt(0.95)) / kNearRimDistance * distance);
  return 1.0 - t * t;
}

void ball_in_cup_rewards(const CupFramePoint& b, std::span<float, kNumBallInCupTasks> rewards) {
  rewards[0] = static_cast<float>(ball_in_cup_catch(b));
  rewards[1] = static_cast<float>(ball_above_base(b));
  rewards[2] = static_cast<float>(ball_above_rim(b));
  rewards[3] = static_cast<float>(ball_near_max(b));
  rewards[4] = static_cast<float>(ball_near_rim(b));
}

}  // namespace ho2::mujoco
