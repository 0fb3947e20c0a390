#include "ball_body.hpp"

#include <cmath>

#include "torso_sensors.hpp"

namespace ho2 {
namespace {

constexpr double kFriction = 1.0;
// goto_ball.xml: a unit ball (inertia 2/5 m r^2 = 0.025) plus the joints' armature
// 0.01. The tensor must be isotropic because the sphere's own frame rolls.
constexpr double kInertia = 0.035;      // kg m^2
constexpr double kSteerDamping = 0.1;   // N m s/rad, goto_ball.xml's steer joint
constexpr double kRollDamping = 0.2;    // N m s/rad, goto_ball.xml's roll joint
constexpr double kMaxSpeed = 200.0;     // m/s and rad/s: beyond this the simulation has blown up

btRigidBody::btRigidBodyConstructionInfo sphere_info(btSphereShape& shape, const BulletSpawn& spawn) {
  btRigidBody::btRigidBodyConstructionInfo info(BulletBall::kMass, nullptr, &shape,
                                                btVector3(kInertia, kInertia, kInertia));
  info.m_startWorldTransform.setIdentity();
  info.m_startWorldTransform.setOrigin(btVector3(spawn.x, spawn.y, BulletBall::kRadius));
  info.m_friction = kFriction;
  info.m_linearDamping = 0;
  info.m_angularDamping = 0;
  return info;
}

bool finite(const btVector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// The torso's left axis (+y): rolling about it moves the ball along the heading.
btVector3 left_axis(double steer) { return btVector3(-std::sin(steer), std::cos(steer), 0); }

}  // namespace

BulletBall::BulletBall(btDynamicsWorld& world, const BulletSpawn& spawn)
    : world_(world), shape_(kRadius), sphere_(sphere_info(shape_, spawn)), steer_angle_(spawn.yaw) {
  sphere_.setActivationState(DISABLE_DEACTIVATION);
  world_.addRigidBody(&sphere_);
}

BulletBall::~BulletBall() { world_.removeRigidBody(&sphere_); }

void BulletBall::apply_action(std::span<const float> action) {
  const btVector3& omega = sphere_.getAngularVelocity();
  const btVector3 left = left_axis(steer_angle_);
  const double steer = kSteerGear * action[0] - kSteerDamping * omega.z();
  const double roll = kRollGear * action[1] - kRollDamping * omega.dot(left);
  sphere_.applyTorque(btVector3(0, 0, steer) + left * roll);
}

void BulletBall::after_substep(double dt) {
  // In the MuJoCo model the ball turns only about the torso's z (steer) and y
  // (roll) axes: omega = steer_rate z + roll_rate y_torso, with y_torso turning as
  // the torso steers. No spin about the heading is possible, so sideways motion
  // slides against friction instead of rolling. Restoring that form after every
  // step is the torso's axle as an ideal (infinitely stiff) constraint.
  const btVector3& omega = sphere_.getAngularVelocity();
  const double steer_rate = omega.z();
  const double roll_rate = omega.dot(left_axis(steer_angle_));
  steer_angle_ = std::remainder(steer_angle_ + steer_rate * dt, 2 * SIMD_PI);
  roll_angle_ += roll_rate * dt;
  sphere_.setAngularVelocity(btVector3(0, 0, steer_rate) + left_axis(steer_angle_) * roll_rate);
}

TorsoKinematics BulletBall::torso() const {
  TorsoKinematics k;
  k.position = sphere_.getCenterOfMassPosition();
  k.orientation = btQuaternion(btVector3(0, 0, 1), steer_angle_);
  k.linear_velocity = sphere_.getLinearVelocity();
  k.angular_velocity = btVector3(0, 0, sphere_.getAngularVelocity().z());  // the torso only yaws
  return k;
}

void BulletBall::write_proprio(const TorsoSensors& sensors, std::span<float> out) const {
  const btVector3& omega = sphere_.getAngularVelocity();
  int i = 0;
  auto put = [&](double v) { out[i++] = static_cast<float>(v); };
  auto put3 = [&](const btVector3& v) {
    put(v.x());
    put(v.y());
    put(v.z());
  };
  put(sphere_.getCenterOfMassPosition().z());
  put(std::sin(roll_angle_));
  put(std::cos(roll_angle_));
  put(std::sin(steer_angle_));
  put(std::cos(steer_angle_));
  put(omega.dot(left_axis(steer_angle_)));
  put(omega.z());
  put3(sensors.accelerometer());
  put3(sensors.gyro());
  put3(sensors.velocimeter());
}

void BulletBall::write_reach_points(std::span<PlanarPoint> out) const {
  const btVector3& c = sphere_.getCenterOfMassPosition();
  out[0] = {c.x(), c.y()};
}

bool BulletBall::state_is_valid() const {
  const btVector3& p = sphere_.getCenterOfMassPosition();
  const btVector3& v = sphere_.getLinearVelocity();
  const btVector3& w = sphere_.getAngularVelocity();
  return finite(p) && finite(v) && finite(w) && std::isfinite(steer_angle_) && std::isfinite(roll_angle_) &&
         v.length() < kMaxSpeed && w.length() < kMaxSpeed;
}

}  // namespace ho2
