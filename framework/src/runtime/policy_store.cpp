#include "policy_store.hpp"

#include <sstream>

#include "byte_codec.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/runtime/acting_policy.hpp"
#include "ho2/runtime/evaluator.hpp"

namespace ho2 {

std::string serialized(const ParameterSet& parameters) {
  std::ostringstream out;
  save_parameters(parameters, out);
  return out.str();
}

void PolicyStore::publish(const ParameterSet& parameters, const ObservationScaling& scaling, std::int64_t version) {
  std::lock_guard lock(mutex_);
  holder_->parameters().copy_from(parameters);
  scaling_ = scaling;
  version_ = version;
}

void PolicyStore::load(const ParamsMessage& message) {
  std::lock_guard lock(mutex_);
  std::istringstream in(message.parameters);
  load_parameters(holder_->parameters(), in);
  scaling_ = message.scaling;
  version_ = message.version;
}

std::int64_t PolicyStore::copy_to(ActingPolicy& policy) const {
  std::lock_guard lock(mutex_);
  policy.copy_parameters(holder_->parameters(), scaling_);
  return version_.load();
}

void PolicyStore::copy_to(Evaluator& evaluator) const {
  std::lock_guard lock(mutex_);
  evaluator.set_parameters(holder_->parameters(), scaling_);
}

ParamsMessage PolicyStore::message() const {
  std::lock_guard lock(mutex_);
  return {version_.load(), scaling_, serialized(holder_->parameters())};
}

std::uint64_t PolicyStore::checksum() const {
  std::lock_guard lock(mutex_);
  return fnv1a(serialized(holder_->parameters()));
}

}  // namespace ho2
