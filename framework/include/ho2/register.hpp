#pragma once
// Plugin-side registration. A plugin source file declares its settings table and
// registers each class it implements, then exports one manifest for the library:
//
//   constexpr ho2::SettingSpec kSettings[] = {
//       {"size", ho2::SettingType::Float, "1.0", 0.1, 10.0, "side of the room (m)", nullptr}};
//   HO2_REGISTER_SIMULATOR(pointmass, PointMass, "1.0.0", "A point mass on a plane", kSettings)
//   HO2_PLUGIN_MANIFEST(HO2_DESCRIPTOR(simulator, pointmass))
//
// The name must be a C identifier (it is part of the exported factory symbol
// ho2_factory_<kind>_<name>) and unique per kind among the loaded plugins; it need
// not match the folder or the library (plugins/template's libho2_template.so
// registers template_simulator, template_policy, ...). Settings
// tables are constexpr C arrays or std::array (std::array<ho2::SettingSpec, 0> for
// none), and descriptors and manifest are constant-initialised, so the loader can
// read them before any code of the plugin runs.
#include <boost/dll/alias.hpp>
#include <cstdint>
#include <iterator>

#include "ho2/abi.hpp"
#include "ho2/build_fingerprint.hpp"
#include "ho2/plugin_api.hpp"
#include "ho2/version.hpp"

#define HO2_DESCRIPTOR(kind, name) ho2_descriptor_##kind##_##name

#define HO2_DETAIL_DESCRIPTOR(kindtag, kindenum, name, version, description, settings)          \
  constexpr ::ho2::PluginDescriptor HO2_DESCRIPTOR(kindtag, name) = {                           \
      ::ho2::PluginKind::kindenum, #name, version, description, std::data(settings),            \
      static_cast<std::uint32_t>(std::size(settings))};

#define HO2_REGISTER_SIMULATOR(name, Class, version, description, settings)                      \
  HO2_DETAIL_DESCRIPTOR(simulator, Simulator, name, version, description, settings)              \
  namespace ho2_factories {                                                                      \
  ::ho2::Simulator* create_simulator_##name(const ::ho2::Settings& s) { return new Class(s); }  \
  }                                                                                              \
  BOOST_DLL_ALIAS(ho2_factories::create_simulator_##name, ho2_factory_simulator_##name)

#define HO2_REGISTER_POLICY(name, Class, version, description, settings)                          \
  HO2_DETAIL_DESCRIPTOR(policy, PolicyHead, name, version, description, settings)                 \
  namespace ho2_factories {                                                                       \
  ::ho2::PolicyHead* create_policy_##name(const ::ho2::Settings& s, const ::ho2::EnvSpec& e,     \
                                          std::uint64_t seed) {                                   \
    return new Class(s, e, seed);                                                                 \
  }                                                                                               \
  }                                                                                               \
  BOOST_DLL_ALIAS(ho2_factories::create_policy_##name, ho2_factory_policy_##name)

#define HO2_REGISTER_INFERENCE(name, Class, version, description, settings)                        \
  HO2_DETAIL_DESCRIPTOR(inference, InferenceEngine, name, version, description, settings)          \
  namespace ho2_factories {                                                                        \
  ::ho2::InferenceEngine* create_inference_##name(const ::ho2::Settings& s) { return new Class(s); } \
  }                                                                                                \
  BOOST_DLL_ALIAS(ho2_factories::create_inference_##name, ho2_factory_inference_##name)

#define HO2_REGISTER_OPTIMIZER(name, Class, version, description, settings)                        \
  HO2_DETAIL_DESCRIPTOR(optimizer, Optimizer, name, version, description, settings)                \
  namespace ho2_factories {                                                                        \
  ::ho2::Optimizer* create_optimizer_##name(const ::ho2::Settings& s,                              \
                                            const ::ho2::OptimizerContext& c) {                    \
    return new Class(s, c);                                                                        \
  }                                                                                                \
  }                                                                                                \
  BOOST_DLL_ALIAS(ho2_factories::create_optimizer_##name, ho2_factory_optimizer_##name)

// Exports the library's manifest; list every HO2_DESCRIPTOR(kind, name) it registers.
// The manifest records this TU's build fingerprint (compiler, dual ABI, Eigen version
// and alignment, ...): the loader refuses the library when it differs from libho2's.
#define HO2_PLUGIN_MANIFEST(...)                                                                  \
  namespace ho2_factories {                                                                       \
  constexpr ::ho2::PluginDescriptor ho2_manifest_entries[] = {__VA_ARGS__};                       \
  constexpr ::ho2::PluginManifest ho2_manifest = {                                                    \
      ::ho2::kManifestMagic, ::ho2::kAbiVersion, HO2_VERSION_STRING, ho2_manifest_entries,        \
      static_cast<std::uint32_t>(std::size(ho2_manifest_entries)), HO2_BUILD_FINGERPRINT};        \
  }                                                                                               \
  BOOST_DLL_ALIAS(ho2_factories::ho2_manifest, ho2_plugin_manifest)
