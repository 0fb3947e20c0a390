#pragma once
// The ball_in_cup task class (see ball_in_cup.hpp for the interface it offers).
// Declared in a header so tests can place the ball directly and read its position in
// the cup's frame.
#include <array>

#include "../mujoco_task.hpp"
#include "ball_in_cup_rewards.hpp"

namespace ho2::mujoco {

inline constexpr int kBallInCupArmJoints = 7;
inline constexpr int kBallInCupActuated = 4;
// Arm joint (0-based) each action entry drives: joints 1, 2, 6 and 7 of Table 7.
inline constexpr std::array<int, kBallInCupActuated> kBallInCupActuatedSlots = {0, 1, 5, 6};
inline constexpr double kStringLength = 0.465;  // HO2 paper, B.2: "a string of 46.5cm length"

class BallInCupTask final : public MujocoTask {
 public:
  explicit BallInCupTask(const Settings& settings);

  // B: the ball's centre in the cup's frame (origin at the centre of the cup's bottom).
  CupFramePoint ball_in_cup_frame() const;
  // Puts the ball's centre at B (cup frame) at rest and recomputes the derived state;
  // for tests and scripted starts between reset and step.
  void place_ball(const CupFramePoint& b);

 private:
  void start_episode(Rng& rng) override;
  void write_action(std::span<const float> clipped) override;
  void write_observation(std::span<float> observation) const override;
  TaskOutcome evaluate(std::span<float> rewards) const override;

  std::array<int, kBallInCupActuated> qpos_adr_{};  // of joints j1, j2, j6, j7
  std::array<int, kBallInCupActuated> dof_adr_{};
  int ball_qpos_adr_ = 0;
  int ball_dof_adr_ = 0;
  int cup_site_ = 0;
  int ball_site_ = 0;
  int bearing_site_ = 0;
  std::array<float, kBallInCupArmJoints> last_command_{};
};

}  // namespace ho2::mujoco
