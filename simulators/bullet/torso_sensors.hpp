#pragma once
// Accelerometer, gyroscope and velocimeter of the torso (HO2 paper, B.4), computed from
// the torso's velocities as MuJoCo's site sensors report them: in the torso frame,
// and the accelerometer measuring specific force (acceleration minus gravity, so a
// torso at rest reads +g upwards).
#include <LinearMath/btVector3.h>

#include "bullet_body.hpp"

namespace ho2 {

class TorsoSensors {
 public:
  explicit TorsoSensors(const btVector3& gravity) : gravity_(gravity) {}

  // Starts from `k` with zero acceleration (an episode's first observation).
  void reset(const TorsoKinematics& k);
  // Finite-differences the linear acceleration over the substep that just ended.
  void after_substep(const TorsoKinematics& k, double dt);

  btVector3 accelerometer() const;
  btVector3 gyro() const;
  btVector3 velocimeter() const;

 private:
  btVector3 to_torso(const btVector3& world) const;

  btVector3 gravity_;
  TorsoKinematics current_;
  btVector3 acceleration_{0, 0, 0};  // world frame
};

}  // namespace ho2
