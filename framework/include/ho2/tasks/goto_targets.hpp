#pragma once
// The "go to one of 3 targets" task (HO2 paper, appendices A.1, B.4, Table 9), independent of the
// body and the physics backend. Pointmass, the MuJoCo and the Bullet plugins share
// it so that the task is the same whatever moves the body.
//
// Task (paper, B.4): a square room [-room_half_size, room_half_size]^2 (metres, the
// floor is z = 0) holds 3 targets; the task index selects the target of interest.
// "The agent receives a sparse reward of +60 if part of its body reaches a square
// surrounding the predicate location, and 0 otherwise. Both the agent spawn
// location and target locations are randomized at the start of each episode."
//
// Every step reports the reward of all 3 tasks (paper, B.2: every transition stores
// the rewards of every task): reward[i] = 60 while a body point lies inside the
// axis-aligned square of half side `target_half_size` around target i, else 0.
// A step inside target k is a success of task k, but no step ever terminates the
// episode: it runs to the time limit and keeps paying +60 per step inside the
// square. Termination must not depend on the task, because every transition is
// learned for every task (paper, B.2: rewards "for all possible tasks ...
// independent of the generating policy"): had reaching target k ended the episode,
// the replayed copy for task j != k would see a terminal state where task j goes
// on, and a +60 without the end that task j's own episodes have.
//
// Observation layout shared by every backend, groups in this order:
//   "proprio"  the body's own state (backend-defined size)
//   "targets"  9 floats: for each target i = 0, 1, 2 the ego-centric coordinates
//              (forward, left, up) of target_i - body_position, i.e. the world
//              offset rotated by -yaw into the body's heading frame (paper, B.4:
//              "the ego-centric coordinates of all target locations")
//   "task"     3 floats: one-hot task index (Table 9: "Task Index 3")
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "ho2/abi.hpp"
#include "ho2/env_spec.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class Rng;

inline constexpr int kGotoNumTargets = 3;
inline constexpr int kGotoTargetsObsSize = 3 * kGotoNumTargets;  // Table 9: "Target locations 9"
inline constexpr int kGotoTaskObsSize = kGotoNumTargets;         // Table 9: "Task Index 3"
inline constexpr float kGotoArrivalReward = 60.0f;               // paper, B.4: "+60"

// Geometry of the room and the targets (metres).
struct GotoTargetsSettings {
  double room_half_size = 1.0;    // the room is [-h, h]^2
  double target_half_size = 0.2;   // half side of the square around each target
  double min_spacing = 0.5;        // least distance between any two of the 3 targets and the spawn point
  double wall_margin = 0.1;        // targets and spawn keep this distance from the walls
};

// Throws std::invalid_argument unless the geometry is usable:
// - room_half_size > wall_margin >= 0 and target_half_size > 0;
// - min_spacing > sqrt(2) * target_half_size, so the spawn point lies outside every
//   target square (no reward before the first action);
// - min_spacing <= 0.3 * L with L = 2 * (room_half_size - wall_margin) the side of
//   the sampling square: 3 exclusion discs then cover at most 3*pi*0.09 < 85% of
//   it, so rejection sampling accepts each point with probability > 15%.
void validate_goto_targets_settings(const GotoTargetsSettings& settings);

// Reads the four geometry settings (names as in goto_targets_setting_specs) and
// validates them.
GotoTargetsSettings goto_targets_settings_from(const Settings& settings);

// Defaults (TOML literals) of the geometry settings, chosen per body.
struct GotoTargetsDefaults {
  const char* room_half_size;
  const char* target_half_size;
  const char* min_spacing;
  const char* wall_margin;
};

// The SettingSpec entries of the geometry: "room_half_size", "target_half_size",
// "min_spacing", "wall_margin". Concatenate them into a plugin's table with
// concat_setting_specs.
constexpr std::array<SettingSpec, 4> goto_targets_setting_specs(const GotoTargetsDefaults& d) {
  return {{
      {"room_half_size", SettingType::Float, d.room_half_size, 0.1, 100.0,
       "half side of the square room (m); the room is [-h, h]^2", nullptr},
      {"target_half_size", SettingType::Float, d.target_half_size, 0.01, 10.0,
       "half side of the square around each target that counts as reached (m)", nullptr},
      {"min_spacing", SettingType::Float, d.min_spacing, 0.0, 100.0,
       "least distance between any two of the 3 targets and the spawn point (m)", nullptr},
      {"wall_margin", SettingType::Float, d.wall_margin, 0.0, 100.0,
       "distance targets and spawn point keep from the walls (m)", nullptr},
  }};
}

// Joins two constexpr settings tables into one.
template <std::size_t N, std::size_t M>
constexpr std::array<SettingSpec, N + M> concat_setting_specs(const std::array<SettingSpec, N>& a,
                                                              const std::array<SettingSpec, M>& b) {
  std::array<SettingSpec, N + M> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = a[i];
  for (std::size_t i = 0; i < M; ++i) out[N + i] = b[i];
  return out;
}

struct PlanarPoint {
  double x = 0.0;
  double y = 0.0;
};

// One episode's random layout (paper, B.4: spawn and targets randomized per episode).
struct GotoTargetsLayout {
  std::array<PlanarPoint, kGotoNumTargets> targets{};  // on the floor, z = 0
  PlanarPoint spawn{};
  double spawn_yaw = 0.0;  // heading at spawn, uniform in [-pi, pi)
};

// Draws a layout: spawn point first, then the 3 targets, each uniform in the
// sampling square [-(h - wall_margin), h - wall_margin]^2 and redrawn until it is at
// least min_spacing from every point drawn before; then the yaw. Deterministic in
// the generator's state. With settings that passed validate_goto_targets_settings
// the per-point draw limit (1000) is hit with probability < 0.85^1000; hitting it
// throws std::logic_error.
GotoTargetsLayout sample_goto_targets_layout(const GotoTargetsSettings& settings, Rng& rng);

// Writes the 9 ego-centric target coordinates (see the layout comment at the top):
// for target i, out[3i..3i+2] = R(-yaw) * (target_i - body), with the target's
// height 0. `out` must hold kGotoTargetsObsSize floats.
void write_egocentric_targets(const GotoTargetsLayout& layout, const std::array<double, 3>& body_position,
                              double yaw, std::span<float> out);

// Writes the one-hot task index; `out` must hold kGotoTaskObsSize floats.
void write_task_one_hot(int task, std::span<float> out);

// True when (x, y) lies inside (or on the edge of) the square around `target`.
bool inside_target_square(const PlanarPoint& target, double half_size, const PlanarPoint& point);

// Writes the sparse multi-task reward (kGotoNumTargets floats): 60 for every target
// whose square contains at least one of `body_points`, else 0. Returns whether the
// target of `active_task` is reached (success of this step).
bool write_goto_rewards(const GotoTargetsLayout& layout, double target_half_size,
                        std::span<const PlanarPoint> body_points, int active_task, std::span<float> rewards);

// Sets the spec fields the task fixes: the groups "proprio" (proprio_size),
// "targets" (9), "task" (3) in this order, observation_size, and the task names
// "target_0", "target_1", "target_2". The caller sets the action bounds, the time
// limit and control_dt.
void set_goto_targets_layout(EnvSpec& spec, int proprio_size);

}  // namespace ho2
