#pragma once
// Helpers every simulator backend needs to keep the Simulator contract
// (ho2/simulator.hpp): clip actions into bounds without allocating, reject
// wrong-sized actions, and detect and report a physics blow-up.
#include <cstddef>
#include <span>

#include "ho2/simulator.hpp"

namespace ho2 {

// Writes action clipped into [low, high] element-wise to `out`. A NaN component
// becomes the midpoint of its bounds (a policy bug must not reach the physics);
// +-infinity clips to the bound. Throws std::invalid_argument when `action` does not
// have low.size() entries (the contract's wrong-size error) or when high or out
// differ in size from low. No allocation unless it throws.
void clip_action(std::span<const float> action, std::span<const float> low, std::span<const float> high,
                 std::span<float> out);

// Throws std::invalid_argument unless `buffer` holds exactly `expected` floats;
// `what` names the buffer in the message ("observation", "rewards").
void require_size(std::span<const float> buffer, std::size_t expected, const char* what);

// True when every value is finite.
bool all_finite(std::span<const float> values);
bool all_finite(std::span<const double> values);

// Blow-up test on raw physics state: true when any position or velocity is
// non-finite or any |velocity| exceeds max_abs_velocity. Backends call it after
// stepping the engine, before writing observations.
bool physics_blew_up(std::span<const double> positions, std::span<const double> velocities,
                     double max_abs_velocity);

// Ends a step whose physics blew up: replaces every non-finite observation entry
// with 0, sets every reward to 0 and returns truncated = blew_up = true (the
// contract: never return non-finite values; a blow-up truncates, it never
// terminates, since the MDP itself did not end).
StepResult blown_up_step(std::span<float> observation, std::span<float> rewards);

}  // namespace ho2
