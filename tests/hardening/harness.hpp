#pragma once
// What one hostile input does to each reader, shared by the mutation test
// (test_hardening.cpp) and the libFuzzer targets (fuzz_*.cpp): the experiment-file
// loader (TOML text and --set strings), the checkpoint reader with everything a
// resume restores from it, and the plugin manifest checks. A run either accepts its
// input or rejects it with an ho2::Error; anything else (another exception, a crash)
// escapes to the caller, which fails.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ho2/abi.hpp"
#include "ho2/errors.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/inference_engine.hpp"
#include "ho2/optimizer.hpp"
#include "ho2/plugin_loader.hpp"
#include "ho2/policy_head.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/replay.hpp"

namespace ho2_hardening {

struct Outcome {
  std::string error_type;  // empty when accepted, else the ho2::Error subclass thrown
  std::string message;
  bool accepted() const { return error_type.empty(); }
};

// The demangled dynamic type of an exception, e.g. "ho2::ConfigError".
std::string type_name(const std::exception& e);

// Runs `f`; an ho2::Error becomes a rejection, every other exception passes through.
template <class F>
Outcome outcome_of(F&& f) {
  try {
    f();
    return {};
  } catch (const ho2::Error& e) {
    return {type_name(e), e.what()};
  }
}

// For the fuzz targets: a rejection without a message is a finding too (other
// exceptions reach libFuzzer by themselves).
inline void require_message(const Outcome& outcome) {
  if (!outcome.accepted() && outcome.message.empty()) std::abort();
}

// ---- experiment files ----
struct ConfigInput {
  std::string toml;
  std::vector<std::string> overrides;  // "section.key=value", as after --set
};
// One byte string for libFuzzer: the TOML text, then a line "--set" and one
// override per line.
ConfigInput split_config_input(std::string_view bytes);
std::string join_config_input(const ConfigInput& input);

class ConfigTarget {
 public:
  // `source`: the file name the text claims (relative plugin paths resolve against
  // its folder). Keeps the plugin libraries mapped, so each input's registry only
  // finds them loaded.
  explicit ConfigTarget(std::filesystem::path source);
  // load_experiment_text; an accepted experiment's resolved TOML (a run's
  // config.toml) must load again, else std::logic_error.
  Outcome run(const ConfigInput& input) const;

 private:
  std::filesystem::path source_;
  ho2::PluginRegistry keep_loaded_;
};

// ---- checkpoints ----
// The file around a payload, as write_checkpoint frames it (header, FNV-1a), so
// mutations of the payload get past the checksum.
std::string seal_checkpoint(std::string_view payload);
std::string_view checkpoint_payload(std::string_view file);

class CheckpointTarget {
 public:
  // A small version of `experiment_file` (8-unit networks, a 300-slot replay, two
  // actors) and a seed checkpoint of it from the real writers, written into
  // `scratch_dir`: a wrapped-around replay of random episodes, a few optimizer
  // steps, evaluations and a metrics row in progress.
  CheckpointTarget(const std::filesystem::path& experiment_file, const std::filesystem::path& scratch_dir);

  const std::string& seed_file() const { return seed_file_; }
  const ho2::CheckpointState& seed_state() const { return seed_state_; }

  Outcome run_file(std::string_view bytes);       // parse_checkpoint, then restore
  Outcome run_payload(std::string_view payload);  // sealed first

 private:
  // What a resume restores (ho2::train's Run::restore): both policies, the
  // optimizer, the random states, the replay; each checked against the experiment.
  // Then a batch is sampled from the replay, as the learner would.
  void restore(const ho2::CheckpointState& state);
  ho2::CheckpointState make_seed_state();

  ho2::Experiment experiment_;
  ho2::PluginPtr<ho2::PolicyHead> policy_, target_policy_;
  ho2::PluginPtr<ho2::InferenceEngine> inference_;
  ho2::PluginPtr<ho2::Optimizer> optimizer_;
  ho2::ReplayBuffer replay_;
  ho2::SegmentBatch batch_;
  std::size_t actors_;
  ho2::CheckpointState seed_state_;
  std::string seed_file_;
};

// ---- plugin manifests ----
// A manifest's plain data in a flat encoding that any byte string decodes to (bytes
// past the end read as zeros), so mutations reach the checks behind the magic:
//   u32 magic, u32 abi_version, u32 num_plugins, u8 has_descriptors,
//   BuildFingerprint (14 x u32), text framework_version, then per descriptor
//   (num_plugins of them, at most kMaxPluginsPerLibrary): u32 kind, text name,
//   text version, text description, u32 num_settings, u8 has_settings, then per
//   setting (at most kMaxSettingsPerPlugin): u32 type, f64 min, f64 max, texts name,
//   default_toml, meaning, choices.
// A text is a u16 length (0xFFFF: nullptr) and its bytes. Pointers cannot be
// mutated meaningfully (any other address is a crash of the test, not of the
// loader): the decoder points them at storage it owns, sized exactly to the counts
// the manifest declares up to the loader's bounds, so a check that reads past a
// bound reads past an allocation (AddressSanitizer reports it); null pointers are
// encoded with their flags.
std::string encode_manifest(const ho2::PluginManifest& manifest);
// The encoded manifests of every libho2_*.so in `plugin_dir`.
std::vector<std::string> plugin_manifests(const std::filesystem::path& plugin_dir);

class ManifestTarget {
 public:
  Outcome run(std::string_view bytes) const;  // decodes, then read_manifest
};

}  // namespace ho2_hardening
