#include "ant_body.hpp"

#include <cmath>

#include "torso_sensors.hpp"

namespace ho2 {
namespace {

// Gym ant.xml geometry: torso sphere r 0.25; each leg a fixed upper part, a thigh
// behind the hip and a foot behind the ankle, capsules of radius 0.08 spanning
// (0.2, 0.2), (0.2, 0.2) and (0.4, 0.4) in the plane.
constexpr double kTorsoRadius = 0.25;
constexpr double kLegRadius = 0.08;
constexpr double kSqrt2 = 1.4142135623730950488;
constexpr double kUpperLegLength = 0.2 * kSqrt2;
constexpr double kThighLength = 0.2 * kSqrt2;
constexpr double kFootLength = 0.4 * kSqrt2;
// Gym's density of 5 makes a 1 kg ant that only MuJoCo's armature keeps stable;
// water-like 100 kg/m^3 gives an 18 kg ant with link mass ratios Featherstone handles.
constexpr double kDensity = 100.0;
constexpr double kHipRange = 30.0 * SIMD_RADS_PER_DEG;  // hip in [-30, 30] deg
constexpr double kAnkleLow = 30.0 * SIMD_RADS_PER_DEG;  // ankle in [30, 70] deg, foot down
constexpr double kAnkleHigh = 70.0 * SIMD_RADS_PER_DEG;
constexpr double kJointDamping = 1.0;  // N m s/rad, applied as a torque
constexpr double kFriction = 1.0;
// Standing on feet lowered to the ankle's lower limit, plus a 2 cm drop.
constexpr double kSpawnHeight = kFootLength * 0.5 + kLegRadius + 0.02;  // sin(30 deg) = 0.5
constexpr double kMaxSpeed = 200.0;  // m/s and rad/s: beyond this the simulation has blown up
// Leg directions, in the MuJoCo plugin's leg order: fl (+x +y), fr (+x -y),
// bl (-x +y), br (-x -y).
constexpr double kLegAngles[BulletAnt::kLegs] = {SIMD_PI / 4, -SIMD_PI / 4, 3 * SIMD_PI / 4, -3 * SIMD_PI / 4};

double capsule_mass(double length) {
  const double r = kLegRadius;
  return kDensity * (SIMD_PI * r * r * length + 4.0 / 3.0 * SIMD_PI * r * r * r);
}

btVector3 capsule_inertia(btCapsuleShapeX& shape, double length) {
  btVector3 inertia;
  shape.calculateLocalInertia(capsule_mass(length), inertia);
  return inertia;
}

double leg_angle(int leg) { return kLegAngles[leg]; }
btVector3 leg_direction(int leg) { return btVector3(std::cos(leg_angle(leg)), std::sin(leg_angle(leg)), 0); }

// Torso = sphere + four upper-leg capsules. Their tensors, shifted to the torso
// centre (parallel axis), sum to a diagonal matrix: the off-diagonal terms of legs
// 90 degrees apart cancel.
btVector3 torso_inertia(btSphereShape& sphere, btCapsuleShapeX& upper_leg, double sphere_mass) {
  btVector3 sphere_inertia;
  sphere.calculateLocalInertia(sphere_mass, sphere_inertia);
  btMatrix3x3 total = btMatrix3x3::getIdentity().scaled(sphere_inertia);
  const double m = capsule_mass(kUpperLegLength);
  const btVector3 principal = capsule_inertia(upper_leg, kUpperLegLength);
  const double c = kUpperLegLength / 2;
  for (int leg = 0; leg < BulletAnt::kLegs; ++leg) {
    const btMatrix3x3 r(btQuaternion(btVector3(0, 0, 1), leg_angle(leg)));
    const btVector3 d = leg_direction(leg);
    btMatrix3x3 shift = btMatrix3x3::getIdentity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) shift[i][j] = m * c * c * ((i == j ? 1.0 : 0.0) - d[i] * d[j]);
    const btMatrix3x3 local = r.scaled(principal) * r.transpose();
    for (int i = 0; i < 3; ++i) total[i] += local[i] + shift[i];
  }
  return btVector3(total[0][0], total[1][1], total[2][2]);
}

bool finite(const btVector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

BulletAnt::BulletAnt(btMultiBodyDynamicsWorld& world, const BulletSpawn& spawn)
    : world_(world),
      torso_sphere_(kTorsoRadius),
      hip_capsule_(kLegRadius, kUpperLegLength),
      thigh_shape_(kLegRadius, kThighLength),
      foot_shape_(kLegRadius, kFootLength) {
  torso_shape_.addChildShape(btTransform::getIdentity(), &torso_sphere_);
  for (int leg = 0; leg < kLegs; ++leg)
    torso_shape_.addChildShape(btTransform(btQuaternion(btVector3(0, 0, 1), leg_angle(leg)),
                                           leg_direction(leg) * (kUpperLegLength / 2)),
                               &hip_capsule_);

  const double sphere_mass = kDensity * 4.0 / 3.0 * SIMD_PI * kTorsoRadius * kTorsoRadius * kTorsoRadius;
  const double torso_mass = sphere_mass + kLegs * capsule_mass(kUpperLegLength);
  body_ = std::make_unique<btMultiBody>(kJoints, torso_mass, torso_inertia(torso_sphere_, hip_capsule_, sphere_mass),
                                        /*fixedBase=*/false, /*canSleep=*/false);
  // Link frames have x along their capsule, so every inertia is diagonal in its frame.
  for (int leg = 0; leg < kLegs; ++leg) {
    const int hip = 2 * leg;
    const int ankle = hip + 1;
    body_->setupRevolute(hip, capsule_mass(kThighLength), capsule_inertia(thigh_shape_, kThighLength), -1,
                         btQuaternion(btVector3(0, 0, 1), -leg_angle(leg)), btVector3(0, 0, 1),
                         leg_direction(leg) * kUpperLegLength, btVector3(kThighLength / 2, 0, 0), true);
    // About the leg's left axis (+y of the link): positive angles lower the foot.
    body_->setupRevolute(ankle, capsule_mass(kFootLength), capsule_inertia(foot_shape_, kFootLength), hip,
                         btQuaternion::getIdentity(), btVector3(0, 1, 0), btVector3(kThighLength / 2, 0, 0),
                         btVector3(kFootLength / 2, 0, 0), true);
  }
  body_->finalizeMultiDof();
  body_->setLinearDamping(0);
  body_->setAngularDamping(0);
  body_->setHasSelfCollision(false);
  body_->setBasePos(btVector3(spawn.x, spawn.y, kSpawnHeight));
  body_->setWorldToBaseRot(btQuaternion(btVector3(0, 0, 1), spawn.yaw).inverse());
  for (int leg = 0; leg < kLegs; ++leg) body_->setJointPos(2 * leg + 1, kAnkleLow);
  world_.addMultiBody(body_.get());

  for (int link = -1; link < kJoints; ++link) {
    auto& collider = colliders_[link + 1];
    collider = std::make_unique<btMultiBodyLinkCollider>(body_.get(), link);
    collider->setCollisionShape(link < 0 ? static_cast<btCollisionShape*>(&torso_shape_)
                                         : link % 2 == 0 ? &thigh_shape_ : &foot_shape_);
    collider->setFriction(kFriction);
    world_.addCollisionObject(collider.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    if (link < 0)
      body_->setBaseCollider(collider.get());
    else
      body_->getLink(link).m_collider = collider.get();
  }
  btAlignedObjectArray<btQuaternion> rotations;
  btAlignedObjectArray<btVector3> offsets;
  body_->forwardKinematics(rotations, offsets);
  body_->updateCollisionObjectWorldTransforms(rotations, offsets);

  for (int j = 0; j < kJoints; ++j) {
    const bool hip = j % 2 == 0;
    limits_[j] = std::make_unique<btMultiBodyJointLimitConstraint>(body_.get(), j, hip ? -kHipRange : kAnkleLow,
                                                                   hip ? kHipRange : kAnkleHigh);
    world_.addMultiBodyConstraint(limits_[j].get());
  }
}

BulletAnt::~BulletAnt() {
  for (auto& limit : limits_) world_.removeMultiBodyConstraint(limit.get());
  for (auto& collider : colliders_) world_.removeCollisionObject(collider.get());
  world_.removeMultiBody(body_.get());
}

void BulletAnt::apply_action(std::span<const float> action) {
  for (int j = 0; j < kJoints; ++j)
    body_->addJointTorque(j, kMaxTorque * action[j] - kJointDamping * body_->getJointVel(j));
}

TorsoKinematics BulletAnt::torso() const {
  TorsoKinematics k;
  k.position = body_->getBasePos();
  k.orientation = body_->getWorldToBaseRot().inverse();
  k.linear_velocity = body_->getBaseVel();
  k.angular_velocity = body_->getBaseOmega();
  return k;
}

btVector3 BulletAnt::foot_tip(int leg) const {
  return colliders_[2 * leg + 2]->getWorldTransform() * btVector3(kFootLength / 2, 0, 0);
}

void BulletAnt::write_proprio(const TorsoSensors& sensors, std::span<float> out) const {
  const btVector3 position = body_->getBasePos();
  const btQuaternion& world_to_torso = body_->getWorldToBaseRot();
  int i = 0;
  auto put = [&](double v) { out[i++] = static_cast<float>(v); };
  auto put3 = [&](const btVector3& v) {
    put(v.x());
    put(v.y());
    put(v.z());
  };
  put(position.z());
  put3(quatRotate(world_to_torso.inverse(), btVector3(0, 0, 1)));  // torso z axis in the world
  for (int leg = 0; leg < kLegs; ++leg) put3(quatRotate(world_to_torso, foot_tip(leg) - position));
  for (int j = 0; j < kJoints; ++j) put(body_->getJointPos(j));
  for (int j = 0; j < kJoints; ++j) put(body_->getJointVel(j));
  put3(sensors.accelerometer());
  put3(sensors.gyro());
  put3(sensors.velocimeter());
}

void BulletAnt::write_reach_points(std::span<PlanarPoint> out) const {
  const btVector3 c = body_->getBasePos();
  out[0] = {c.x(), c.y()};
  for (int leg = 0; leg < kLegs; ++leg) {
    const btVector3 tip = foot_tip(leg);
    out[1 + leg] = {tip.x(), tip.y()};
  }
}

bool BulletAnt::state_is_valid() const {
  const btVector3 v = body_->getBaseVel();
  const btVector3 w = body_->getBaseOmega();
  if (!finite(body_->getBasePos()) || !finite(v) || !finite(w)) return false;
  if (v.length() >= kMaxSpeed || w.length() >= kMaxSpeed) return false;
  for (int j = 0; j < kJoints; ++j) {
    const double q = body_->getJointPos(j);
    const double qd = body_->getJointVel(j);
    if (!std::isfinite(q) || !std::isfinite(qd) || std::abs(qd) >= kMaxSpeed) return false;
  }
  return true;
}

}  // namespace ho2
