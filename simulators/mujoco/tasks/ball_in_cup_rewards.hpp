#pragma once
// The five ball-in-cup rewards of the HO2 paper (appendix B.2, after Table 8), as plain functions
// of B, the ball's centre in the cup's frame (metres; origin at the centre of the
// cup's bottom, z along the cup's axis out of the opening). The task computes B by
// forward kinematics every step; these functions are tested against hand-computed
// values without physics.
#include <array>
#include <span>

namespace ho2::mujoco {

using CupFramePoint = std::array<double, 3>;  // B = (B_x, B_y, B_z)

inline constexpr double kCupRadius = 0.11;         // paper: "a radius of 11cm"
inline constexpr double kCupHeight = 0.17;         // paper: "height of 17cm"
inline constexpr double kBallNearMaxHeight = 0.3;  // BALL_NEAR_MAX threshold
inline constexpr double kNearRimDistance = 0.5;    // BALL_NEAR_RIM: 0.95 loss at this distance

// The tasks, in the order of the reward vector and of task_names.
inline constexpr int kNumBallInCupTasks = 5;
inline constexpr std::array<const char*, kNumBallInCupTasks> kBallInCupTaskNames = {
    "catch", "ball_above_base", "ball_above_rim", "ball_near_max", "ball_near_rim"};

// CATCH: 1 iff 0.17 > B_z > 0 and ||B_xy|| < 0.11 (the ball is inside the cup's volume).
double ball_in_cup_catch(const CupFramePoint& b);
// BALL_ABOVE_BASE: 1 iff B_z > 0.
double ball_above_base(const CupFramePoint& b);
// BALL_ABOVE_RIM: 1 iff B_z > 0.17.
double ball_above_rim(const CupFramePoint& b);
// BALL_NEAR_MAX: 1 iff B_z > 0.3.
double ball_near_max(const CupFramePoint& b);
// BALL_NEAR_RIM: 1 - tanh^2(atanh(sqrt(0.95)) / 0.5 * ||B - (0, 0, 0.17)||), which is 1 at
// the centre of the opening and 0.05 at 0.5 m from it.
double ball_near_rim(const CupFramePoint& b);

// Writes the five rewards in kBallInCupTaskNames order.
void ball_in_cup_rewards(const CupFramePoint& b, std::span<float, kNumBallInCupTasks> rewards);

}  // namespace ho2::mujoco
