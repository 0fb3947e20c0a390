#pragma once
// The Ant of the HO2 paper's appendix A.1: a spherical torso with four legs, two torque-controlled
// hinges per leg (hip yaw about the torso's z, ankle pitch lowering the foot), with
// the geometry, joint ranges and leg order (fl, fr, bl, br) of
// simulators/mujoco/models/goto_ant.xml (Gym's ant), built as one Featherstone
// btMultiBody with a floating base.
#include <array>
#include <memory>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "bullet_body.hpp"

namespace ho2 {

class BulletAnt final : public BulletBody {
 public:
  static constexpr int kLegs = 4;
  static constexpr int kJoints = 2 * kLegs;  // link 2l: hip of leg l, link 2l + 1: its ankle
  static constexpr int kActionSize = kJoints;  // paper, Table 9
  static constexpr int kProprioSize = 41;      // paper, Table 9
  // N m at |action| = 1, every joint. Not MuJoCo's gear 150: that model is a 1 kg
  // ant (density 5) whose joints carry armature 1 kg m^2, which Bullet lacks; this
  // one has real link masses (see ant_body.cpp) and a torque that lifts them alike.
  static constexpr double kMaxTorque = 40.0;

  BulletAnt(btMultiBodyDynamicsWorld& world, const BulletSpawn& spawn);
  ~BulletAnt() override;

  int action_size() const override { return kActionSize; }
  int proprio_size() const override { return kProprioSize; }
  int reach_point_count() const override { return 1 + kLegs; }  // torso centre, feet

  void apply_action(std::span<const float> action) override;
  void after_substep(double dt) override {}
  TorsoKinematics torso() const override;
  void write_proprio(const TorsoSensors& sensors, std::span<float> out) const override;
  void write_reach_points(std::span<PlanarPoint> out) const override;
  bool state_is_valid() const override;

  // World position of the tip of leg `leg`'s foot (MuJoCo's `*_foot` site).
  btVector3 foot_tip(int leg) const;
  const btMultiBody& multibody() const { return *body_; }

 private:
  btMultiBodyDynamicsWorld& world_;
  btSphereShape torso_sphere_;
  btCapsuleShapeX hip_capsule_;  // the fixed upper leg, part of the torso
  btCompoundShape torso_shape_;
  btCapsuleShapeX thigh_shape_;
  btCapsuleShapeX foot_shape_;
  std::unique_ptr<btMultiBody> body_;
  std::array<std::unique_ptr<btMultiBodyLinkCollider>, 1 + kJoints> colliders_;  // base first
  std::array<std::unique_ptr<btMultiBodyJointLimitConstraint>, kJoints> limits_;
};

}  // namespace ho2
