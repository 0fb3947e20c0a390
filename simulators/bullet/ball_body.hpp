#pragma once
// The Ball of the HO2 paper's appendix A.1: a rolling sphere driven by a yaw ("steer") torque about the
// vertical and a forward roll torque about the heading's left axis (positive rolls
// it forwards). The MuJoCo model carries the sphere on an upright torso that yaws;
// here the sphere is one free rigid body and the torso frame is the upright frame
// whose yaw (the steer angle) integrates the sphere's spin about the vertical, and
// whose roll angle integrates its spin about the left axis. Masses, gears and joint
// damping are those of simulators/mujoco/models/goto_ball.xml.
#include <memory>

#include <btBulletDynamicsCommon.h>

#include "bullet_body.hpp"

namespace ho2 {

class BulletBall final : public BulletBody {
 public:
  static constexpr int kActionSize = 2;   // paper, Table 9
  static constexpr int kProprioSize = 16;  // paper, Table 9
  static constexpr double kRadius = 0.25;  // m
  static constexpr double kMass = 1.5;     // kg: ball 1 + head 0.5
  static constexpr double kSteerGear = 0.5;  // N m at |action| = 1
  static constexpr double kRollGear = 2.0;   // N m at |action| = 1

  BulletBall(btDynamicsWorld& world, const BulletSpawn& spawn);
  ~BulletBall() override;

  int action_size() const override { return kActionSize; }
  int proprio_size() const override { return kProprioSize; }
  int reach_point_count() const override { return 1; }  // the centre

  void apply_action(std::span<const float> action) override;
  void after_substep(double dt) override;
  TorsoKinematics torso() const override;
  void write_proprio(const TorsoSensors& sensors, std::span<float> out) const override;
  void write_reach_points(std::span<PlanarPoint> out) const override;
  bool state_is_valid() const override;

  double steer_angle() const { return steer_angle_; }
  const btRigidBody& sphere() const { return sphere_; }

 private:
  btDynamicsWorld& world_;
  btSphereShape shape_;
  btRigidBody sphere_;
  double steer_angle_;      // yaw of the torso frame (rad), wrapped to [-pi, pi]
  double roll_angle_ = 0;  // accumulated forward roll (rad)
};

}  // namespace ho2
