#include "torso_sensors.hpp"

#include <LinearMath/btQuaternion.h>

namespace ho2 {

void TorsoSensors::reset(const TorsoKinematics& k) {
  current_ = k;
  acceleration_.setZero();
}

void TorsoSensors::after_substep(const TorsoKinematics& k, double dt) {
  acceleration_ = (k.linear_velocity - current_.linear_velocity) / dt;
  current_ = k;
}

btVector3 TorsoSensors::to_torso(const btVector3& world) const {
  return quatRotate(current_.orientation.inverse(), world);
}

btVector3 TorsoSensors::accelerometer() const { return to_torso(acceleration_ - gravity_); }
btVector3 TorsoSensors::gyro() const { return to_torso(current_.angular_velocity); }
btVector3 TorsoSensors::velocimeter() const { return to_torso(current_.linear_velocity); }

}  // namespace ho2
