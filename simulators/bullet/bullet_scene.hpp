#pragma once
// One episode's Bullet world for goto_targets: a ground plane, the four walls of the
// square room and one body. Every episode builds a fresh scene, so no solver cache,
// broadphase pair order or warm-started contact of an earlier episode can leak into
// the next one: reset(seed) is bit-reproducible by construction.
#include <array>
#include <memory>
#include <span>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "bullet_body.hpp"
#include "torso_sensors.hpp"

namespace ho2 {

enum class BulletBodyKind { Ball, Ant };

struct BulletSceneConfig {
  BulletBodyKind body = BulletBodyKind::Ball;
  double room_half_size = 4.0;  // the floor inside the walls is [-h, h]^2 (m)
  double physics_dt = 0.01;  // one Bullet step (s): the MuJoCo models' timestep
  int substeps = 5;          // Bullet steps per control step: MuJoCo's frame skip
};

class BulletScene {
 public:
  BulletScene(const BulletSceneConfig& config, const BulletSpawn& spawn);
  ~BulletScene();
  BulletScene(const BulletScene&) = delete;
  BulletScene& operator=(const BulletScene&) = delete;

  // One control step: `substeps` Bullet steps of `physics_dt` with the torques of
  // `action` (already clipped to [-1, 1]). Returns false, and stops stepping, as
  // soon as the body's state is invalid (a blow-up).
  bool step(std::span<const float> action);

  const BulletBody& body() const { return *body_; }
  BulletBody& body() { return *body_; }
  const TorsoSensors& sensors() const { return sensors_; }
  btMultiBodyDynamicsWorld& world() { return world_; }
  const BulletSceneConfig& config() const { return config_; }

 private:
  void add_static(btCollisionShape& shape, const btTransform& pose, double friction, std::size_t slot);

  BulletSceneConfig config_;
  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btMultiBodyConstraintSolver solver_;
  btMultiBodyDynamicsWorld world_;

  btStaticPlaneShape ground_shape_;
  btBoxShape wall_shape_;
  // Ground and four walls; static bodies need no motion state.
  std::array<std::unique_ptr<btRigidBody>, 5> statics_;

  std::unique_ptr<BulletBody> body_;
  TorsoSensors sensors_;
};

}  // namespace ho2
