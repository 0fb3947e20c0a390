#pragma once
// The three goto_targets bodies: model file, how the root is placed at spawn, the
// points that count as "part of the body" for reaching a target, and the proprio
// layout as a list of sensor slices (HO2 paper, B.4: "body height, position of the
// end-effectors, the positions and velocities of its joints and sensor readings
// from an accelerometer, gyroscope and velocimeter attached to its torso";
// sizes from Table 9). README "goto_targets observation layout" lists every slot.
#include <span>
#include <string_view>

namespace ho2::mujoco {

// How a proprio slice is made from a sensor's values.
enum class SlotTransform {
  Copy,    // the values as they are
  SinCos,  // one angle becomes (sin, cos): unbounded spin angles stay bounded
};

struct ProprioSlot {
  const char* sensor;  // sensor name in the MJCF
  int first;           // first component of the sensor used
  int count;           // components used
  SlotTransform transform;
  constexpr int size() const { return transform == SlotTransform::SinCos ? 2 * count : count; }
};

enum class RootKind {
  Planar,  // slide joints root_x, root_y and the hinge `steer` carry position and yaw
  Free,    // free joint `root`
};

struct GotoBody {
  const char* name;        // value of the `body` setting
  const char* model_file;  // in the models directory
  RootKind root;
  int proprio_size;  // Table 9
  std::span<const ProprioSlot> proprio;
  std::span<const char* const> reach_sites;  // sites whose (x, y) can reach a target
};

// The body the `body` setting names; throws std::invalid_argument otherwise.
const GotoBody& goto_body(std::string_view name);

inline constexpr int kMaxReachSites = 5;

}  // namespace ho2::mujoco
