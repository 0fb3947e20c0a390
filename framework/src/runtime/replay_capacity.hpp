#pragma once
// The replay's slots are allocated when a run starts: a capacity whose buffer
// cannot fit in memory is refused then, not hours later by the kernel.
#include <cstdint>

#include "ho2/env_spec.hpp"
#include "ho2/experiment_config.hpp"

namespace ho2 {

// runner.replay_capacity, or a ConfigError naming the largest capacity that fits in
// the memory available now (MemAvailable of /proc/meminfo; unchecked where that
// cannot be read).
std::int64_t replay_capacity_that_fits(const ExperimentConfig& config, const EnvSpec& env);

}  // namespace ho2
