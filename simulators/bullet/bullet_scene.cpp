#include "bullet_scene.hpp"

#include "ant_body.hpp"
#include "ball_body.hpp"

namespace ho2 {
namespace {

constexpr double kGravity = 9.81;
constexpr double kWallHalfThickness = 0.1;
constexpr double kWallHalfHeight = 0.5;
constexpr double kGroundFriction = 1.0;
constexpr double kWallFriction = 0.5;

std::unique_ptr<BulletBody> make_body(BulletBodyKind kind, btMultiBodyDynamicsWorld& world,
                                      const BulletSpawn& spawn) {
  if (kind == BulletBodyKind::Ant) return std::make_unique<BulletAnt>(world, spawn);
  return std::make_unique<BulletBall>(world, spawn);
}

}  // namespace

BulletScene::BulletScene(const BulletSceneConfig& config, const BulletSpawn& spawn)
    : config_(config),
      dispatcher_(&collision_config_),
      world_(&dispatcher_, &broadphase_, &solver_, &collision_config_),
      ground_shape_(btVector3(0, 0, 1), 0),
      wall_shape_(btVector3(config.room_half_size + 2 * kWallHalfThickness, kWallHalfThickness, kWallHalfHeight)),
      sensors_(btVector3(0, 0, -kGravity)) {
  world_.setGravity(btVector3(0, 0, -kGravity));
  // Split impulse moves the position correction of small violations into a pass
  // that Featherstone joint-limit rows never get: a motor pushing against a limit
  // then drifts 0.1 rad beyond it. Without it, every row corrects with Baumgarte
  // (m_erp) in the velocity solve, and limits hold.
  world_.getSolverInfo().m_splitImpulse = 0;

  add_static(ground_shape_, btTransform::getIdentity(), kGroundFriction, 0);
  // Walls stand just outside the floor square; the y-facing pair is the x-facing
  // pair turned by 90 degrees.
  const double offset = config.room_half_size + kWallHalfThickness;
  const btQuaternion turned(btVector3(0, 0, 1), SIMD_HALF_PI);
  const btQuaternion straight = btQuaternion::getIdentity();
  add_static(wall_shape_, btTransform(straight, btVector3(0, offset, kWallHalfHeight)), kWallFriction, 1);
  add_static(wall_shape_, btTransform(straight, btVector3(0, -offset, kWallHalfHeight)), kWallFriction, 2);
  add_static(wall_shape_, btTransform(turned, btVector3(offset, 0, kWallHalfHeight)), kWallFriction, 3);
  add_static(wall_shape_, btTransform(turned, btVector3(-offset, 0, kWallHalfHeight)), kWallFriction, 4);

  body_ = make_body(config.body, world_, spawn);
  sensors_.reset(body_->torso());
}

BulletScene::~BulletScene() {
  body_.reset();  // removes its objects from the world
  for (auto& s : statics_) world_.removeRigidBody(s.get());
}

void BulletScene::add_static(btCollisionShape& shape, const btTransform& pose, double friction, std::size_t slot) {
  btRigidBody::btRigidBodyConstructionInfo info(0, nullptr, &shape);
  info.m_startWorldTransform = pose;
  info.m_friction = friction;
  statics_[slot] = std::make_unique<btRigidBody>(info);
  world_.addRigidBody(statics_[slot].get());
}

bool BulletScene::step(std::span<const float> action) {
  for (int i = 0; i < config_.substeps; ++i) {
    body_->apply_action(action);
    // maxSubSteps = 0: exactly one step of physics_dt, no internal accumulator whose
    // rounding could add or drop a step.
    world_.stepSimulation(config_.physics_dt, 0);
    body_->after_substep(config_.physics_dt);
    if (!body_->state_is_valid()) return false;
    sensors_.after_substep(body_->torso(), config_.physics_dt);
  }
  return true;
}

}  // namespace ho2
