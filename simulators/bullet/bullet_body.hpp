#pragma once
// A controllable body of the goto_targets scene (a ball or an ant), built in code
// into a Bullet world. The scene drives it through this interface: motor torques
// before every physics substep, book-keeping after it, and read-outs of the torso,
// the proprioception and the points that count for reaching a target. Layouts
// and conventions are the MuJoCo plugin's (simulators/mujoco/README.md).
#include <span>

#include <LinearMath/btQuaternion.h>
#include <LinearMath/btVector3.h>

#include "ho2/tasks/goto_targets.hpp"

namespace ho2 {

// Pose and velocities of the frame the torso sensors are attached to, in world
// coordinates. `orientation` rotates torso-frame vectors into the world frame.
struct TorsoKinematics {
  btVector3 position{0, 0, 0};
  btQuaternion orientation{0, 0, 0, 1};
  btVector3 linear_velocity{0, 0, 0};
  btVector3 angular_velocity{0, 0, 0};
};

// Where a body starts: floor position (m) and heading (rad, about +z).
struct BulletSpawn {
  double x = 0;
  double y = 0;
  double yaw = 0;
};

class TorsoSensors;

class BulletBody {
 public:
  virtual ~BulletBody() = default;

  virtual int action_size() const = 0;
  virtual int proprio_size() const = 0;
  // Number of reach points: the floor positions whose entering a target square
  // counts as "part of its body reaches" it (HO2 paper, B.4).
  virtual int reach_point_count() const = 0;

  // Turns an action already clipped to [-1, 1] into motor torques for the next
  // substep (Bullet clears applied torques after every stepSimulation).
  virtual void apply_action(std::span<const float> action) = 0;
  // Called after every substep of `dt` seconds.
  virtual void after_substep(double dt) = 0;

  virtual TorsoKinematics torso() const = 0;
  // Writes proprio_size() values; the layout is the plugin README's.
  virtual void write_proprio(const TorsoSensors& sensors, std::span<float> out) const = 0;
  // Writes reach_point_count() points (the MuJoCo plugin's reach sites).
  virtual void write_reach_points(std::span<PlanarPoint> out) const = 0;
  // False once the state holds a NaN/Inf or a velocity beyond any physical motion
  // of this body: the simulation has blown up.
  virtual bool state_is_valid() const = 0;
};

}  // namespace ho2
