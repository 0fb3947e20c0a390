#pragma once
// The policy the acting side runs (Acme's variable source): the learner publishes
// its parameters with the observation scaling they were trained with and their
// version, the learner steps they have seen; actors and the evaluation copy the
// newest. In one process the trainer's learner publishes into it; on an actor rank
// of a distributed run the parameters rank 0 sent are loaded into it.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "ho2/plugin_ptr.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/runtime/actor_messages.hpp"

namespace ho2 {

class ActingPolicy;
class Evaluator;
class ParameterSet;

// The parameters as save_parameters writes them.
std::string serialized(const ParameterSet& parameters);

class PolicyStore {
 public:
  // `holder`: a policy of the experiment whose parameters hold the published ones.
  explicit PolicyStore(PluginPtr<PolicyHead> holder) : holder_(std::move(holder)) {}

  void publish(const ParameterSet& parameters, const ObservationScaling& scaling, std::int64_t version);
  // Parameters a learner serialised; a SerializationError when they do not fit.
  void load(const ParamsMessage& message);

  // The newest version, -1 before the first publish or load.
  std::int64_t version() const { return version_.load(); }
  // Copies the newest into an actor's policy (returning its version) or the evaluator.
  std::int64_t copy_to(ActingPolicy& policy) const;
  void copy_to(Evaluator& evaluator) const;
  ParamsMessage message() const;
  std::uint64_t checksum() const;  // of the serialised parameters (an actor rank's goodbye)

 private:
  mutable std::mutex mutex_;
  PluginPtr<PolicyHead> holder_;
  ObservationScaling scaling_;
  std::atomic<std::int64_t> version_{-1};
};

}  // namespace ho2
