#pragma once
// Factory signatures, one per plugin kind, and the symbol names they are exported
// under. Shared by the registration macros (plugin side) and the loader.
#include <cstdint>
#include <string>

#include "ho2/abi.hpp"
#include "ho2/env_spec.hpp"
#include "ho2/settings.hpp"

namespace ho2 {

class Simulator;
class PolicyHead;
class InferenceEngine;
class Optimizer;
struct OptimizerContext;

using SimulatorFactory = Simulator*(const Settings&);
using PolicyHeadFactory = PolicyHead*(const Settings&, const EnvSpec&, std::uint64_t seed);
using InferenceEngineFactory = InferenceEngine*(const Settings&);
using OptimizerFactory = Optimizer*(const Settings&, const OptimizerContext&);

template <class T> struct PluginTraits;
template <> struct PluginTraits<Simulator> {
  static constexpr PluginKind kind = PluginKind::Simulator;
  using Factory = SimulatorFactory;
};
template <> struct PluginTraits<PolicyHead> {
  static constexpr PluginKind kind = PluginKind::PolicyHead;
  using Factory = PolicyHeadFactory;
};
template <> struct PluginTraits<InferenceEngine> {
  static constexpr PluginKind kind = PluginKind::InferenceEngine;
  using Factory = InferenceEngineFactory;
};
template <> struct PluginTraits<Optimizer> {
  static constexpr PluginKind kind = PluginKind::Optimizer;
  using Factory = OptimizerFactory;
};

inline constexpr const char* kManifestSymbol = "ho2_plugin_manifest";

// "ho2_factory_<kind>_<name>": the alias a plugin's factory is exported under.
inline std::string factory_symbol(PluginKind kind, const std::string& name) {
  return std::string("ho2_factory_") + kind_name(kind) + "_" + name;
}

}  // namespace ho2
