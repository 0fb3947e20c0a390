#include "faults.hpp"

#include <cmath>

#include "ho2/ad/parameter_set.hpp"

namespace ho2 {

std::string first_non_finite(const ParameterSet& parameters) {
  for (const auto& p : parameters)
    if (!p.value.allFinite()) return p.name;
  return {};
}

std::string non_finite_step(const Metrics& metrics, const ParameterSet& policy, const ParameterSet& target) {
  for (const auto& [name, value] : metrics)
    if (!std::isfinite(value)) return "returned " + name + " = " + std::to_string(value);
  if (const std::string bad = first_non_finite(policy); !bad.empty())
    return "left the policy parameter '" + bad + "' non-finite";
  if (const std::string bad = first_non_finite(target); !bad.empty())
    return "left the target policy parameter '" + bad + "' non-finite";
  return {};
}

PluginFault plugin_threw(std::string_view where, std::string_view kind, std::string_view name, std::string_view call,
                         const std::exception& e) {
  std::string message(where);
  if (!message.empty()) message.append(": ");
  message.append(kind).append(" plugin '").append(name).append("' threw in ").append(call);
  message.append(": ").append(e.what());
  return PluginFault(message);
}

void rethrow_with(std::string_view prefix, std::string_view suffix) {
  const auto annotated = [&](const std::exception& e) {
    std::string message(prefix);
    return message.append(e.what()).append(suffix);
  };
  try {
    throw;
  } catch (const PluginFault& e) {
    throw PluginFault(annotated(e));
  } catch (const WriteError& e) {
    throw WriteError(annotated(e));
  } catch (const std::exception& e) {
    throw Error(annotated(e));
  }
}

void FirstFailure::capture_current() {
  std::lock_guard lock(mutex_);
  if (first_) return;
  first_ = std::current_exception();
  raised_.store(true);
}

}  // namespace ho2
