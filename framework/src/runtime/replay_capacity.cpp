#include "replay_capacity.hpp"

#include <fstream>
#include <string>
#include <string_view>

#include "ho2/errors.hpp"
#include "ho2/runtime/replay.hpp"

namespace ho2 {
namespace {

// MemAvailable in bytes, or -1 when /proc/meminfo does not say.
std::int64_t available_memory_bytes() {
  // Lines "Key: value [kB]"; some keys have no unit, so read line by line.
  std::ifstream meminfo("/proc/meminfo");
  constexpr std::string_view kKey = "MemAvailable:";
  for (std::string line; std::getline(meminfo, line);)
    if (line.starts_with(kKey)) return std::stoll(line.substr(kKey.size())) * 1024;
  return -1;
}

}  // namespace

std::int64_t replay_capacity_that_fits(const ExperimentConfig& config, const EnvSpec& env) {
  const std::int64_t capacity = config.runner.get_int("replay_capacity");
  const std::int64_t available = available_memory_bytes();
  const std::int64_t per_slot = ReplayBuffer::bytes_per_slot(env);
  if (available < 0 || capacity <= available / per_slot) return capacity;
  const auto mib = [](std::int64_t bytes) { return std::to_string(bytes / (std::int64_t(1) << 20)) + " MiB"; };
  throw ConfigError({config.diagnostic(
      "runner.replay_capacity",
      std::to_string(capacity) + " slots of " + std::to_string(per_slot) + " bytes need " + mib(capacity * per_slot) +
          ", this machine has " + mib(available) + " available: the largest capacity that fits is " +
          std::to_string(available / per_slot) + " (leave room for the learner's batches and the actors)")});
}

}  // namespace ho2
