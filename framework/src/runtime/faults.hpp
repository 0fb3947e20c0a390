#pragma once
// What the runtime does when a plugin misbehaves (docs/reliability.md): the check of
// an optimizer step for non-finite values, the messages that name the plugin, and the
// hand-over of the first failure of any thread of a run to the main thread, which
// rethrows it once the other threads have stopped. (Observations and rewards are
// checked with ho2::all_finite of ho2/sim/action.hpp.)
#include <atomic>
#include <exception>
#include <mutex>
#include <string>
#include <string_view>

#include "ho2/errors.hpp"
#include "ho2/optimizer.hpp"

namespace ho2 {

class ParameterSet;

// The name of the first parameter with a non-finite entry, or empty.
std::string first_non_finite(const ParameterSet& parameters);

// Why an optimizer step cannot be kept, as "returned loss = nan" or "left the policy
// parameter 'w' non-finite"; empty when every metric and parameter is finite.
std::string non_finite_step(const Metrics& metrics, const ParameterSet& policy, const ParameterSet& target);

// "<where>: <kind> plugin '<name>' threw in <call>: <what>" (without "<where>: " when
// `where` is empty: the caller's caller knows the place).
PluginFault plugin_threw(std::string_view where, std::string_view kind, std::string_view name, std::string_view call,
                         const std::exception& e);

// Rethrows the exception being handled (call in a catch block) with `prefix` in front
// of its message and `suffix` after it, as the same kind: PluginFault, WriteError, or
// else ho2::Error. Anything not a std::exception is rethrown as it is.
[[noreturn]] void rethrow_with(std::string_view prefix, std::string_view suffix);

// The first exception any thread of a run reports; the later ones are usually its
// consequences and are dropped.
class FirstFailure {
 public:
  // Keeps the exception being handled unless one is kept already (call in a catch block).
  void capture_current();
  bool raised() const { return raised_.load(); }
  [[noreturn]] void rethrow() const { std::rethrow_exception(first_); }

 private:
  std::mutex mutex_;
  std::exception_ptr first_;
  std::atomic<bool> raised_{false};
};

}  // namespace ho2
