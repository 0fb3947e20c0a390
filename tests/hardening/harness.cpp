#include "harness.hpp"

#include <cxxabi.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <typeinfo>
#include <vector>  // before boost/dll: boost/dll/library_info.hpp needs it

#include <boost/dll/shared_library.hpp>

#include "ho2/ad/serialization.hpp"
#include "ho2/plugin_api.hpp"
#include "ho2/plugin_manifest.hpp"
#include "ho2/rng.hpp"

namespace ho2_hardening {

namespace fs = std::filesystem;

std::string type_name(const std::exception& e) {
  int status = 0;
  char* demangled = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
  std::string name = status == 0 ? demangled : typeid(e).name();
  std::free(demangled);
  return name;
}

// ---------------------------------------------------------------- experiment files

namespace {
constexpr std::string_view kSetMarker = "\n--set\n";
}  // namespace

ConfigInput split_config_input(std::string_view bytes) {
  const std::size_t marker = bytes.find(kSetMarker);
  ConfigInput input;
  input.toml = std::string(bytes.substr(0, marker));
  if (marker == std::string_view::npos) return input;
  std::istringstream rest(std::string(bytes.substr(marker + kSetMarker.size())));
  for (std::string line; std::getline(rest, line);) input.overrides.push_back(line);
  return input;
}

std::string join_config_input(const ConfigInput& input) {
  std::string out = input.toml;
  if (input.overrides.empty()) return out;
  out += kSetMarker;
  for (const auto& o : input.overrides) out += o + "\n";
  return out;
}

ConfigTarget::ConfigTarget(fs::path source)
    : source_(std::move(source)), keep_loaded_(ho2::PluginRegistry::search_path()) {}

Outcome ConfigTarget::run(const ConfigInput& input) const {
  return outcome_of([&] {
    const ho2::ExperimentConfig config = ho2::load_experiment_text(input.toml, source_, input.overrides);
    const std::string resolved = config.resolved_toml();
    try {
      ho2::load_experiment_text(resolved, source_);
    } catch (const ho2::Error& e) {
      throw std::logic_error("the resolved TOML of an accepted experiment does not load again: " +
                             std::string(e.what()) + "\n" + resolved);
    }
  });
}

// ---------------------------------------------------------------- checkpoints

namespace {

constexpr char kCheckpointMagic[8] = {'H', 'O', '2', 'C', 'K', 'P', 'T', '\0'};
constexpr std::size_t kCheckpointHeader = sizeof kCheckpointMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

std::string saved(const ho2::ParameterSet& params) {
  std::ostringstream out;
  ho2::save_parameters(params, out);
  return out.str();
}

void load_archive(ho2::ParameterSet& params, const std::string& blob) {
  std::istringstream in(blob);
  ho2::load_parameters(params, in);
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The corpus experiment: the point mass as shipped, with networks and replay small
// enough that a restore takes well under a millisecond.
ho2::ExperimentConfig small_pointmass(const fs::path& experiment_file) {
  return ho2::load_experiment(experiment_file, {"policy.torso=[8]", "policy.head=[8]", "optimizer.critic_torso=[8]",
                                                "runner.replay_capacity=300", "runner.actors=2"});
}

// Random episodes of the experiment's shape, until the ring has wrapped.
void fill_replay(ho2::ReplayBuffer& replay, const ho2::EnvSpec& env, int num_options, ho2::Rng& rng) {
  std::int64_t slots = 0;
  while (slots < 2 * replay.capacity()) {
    ho2::Episode e;
    e.observation_size = env.observation_size;
    e.action_size = env.action_size;
    e.num_tasks = env.num_tasks();
    const int length = 5 + static_cast<int>(rng.next() % 20);
    e.clear(static_cast<int>(rng.next() % static_cast<std::uint64_t>(env.num_tasks())));
    for (int i = 0; i < (length + 1) * env.observation_size; ++i) e.observations.push_back(static_cast<float>(rng.normal()));
    for (int i = 0; i < length * env.action_size; ++i) e.actions.push_back(static_cast<float>(rng.uniform() * 2 - 1));
    for (int i = 0; i < length * env.num_tasks(); ++i) e.rewards.push_back(static_cast<float>(rng.uniform()));
    for (int i = 0; i < length; ++i) {
      e.options.push_back(static_cast<int>(rng.next() % static_cast<std::uint64_t>(num_options)));
      e.log_probs.push_back(static_cast<float>(-rng.uniform()));
    }
    e.terminated = rng.next() % 2 == 0;
    replay.append(e);
    slots += length + 1;
  }
}

}  // namespace

std::string seal_checkpoint(std::string_view payload) { return ho2::seal_checkpoint_payload(payload); }

std::string_view checkpoint_payload(std::string_view file) {
  if (file.size() < kCheckpointHeader + sizeof(std::uint64_t)) return {};
  return file.substr(kCheckpointHeader, file.size() - kCheckpointHeader - sizeof(std::uint64_t));
}

CheckpointTarget::CheckpointTarget(const fs::path& experiment_file, const fs::path& scratch_dir)
    : experiment_(small_pointmass(experiment_file)), policy_(experiment_.make_policy()),
      target_policy_(experiment_.make_policy()), inference_(experiment_.make_inference()),
      optimizer_(experiment_.make_optimizer(experiment_.optimizer_context(*policy_, *target_policy_, *inference_))),
      replay_(experiment_.env(), experiment_.config().runner.get_int("replay_capacity")),
      actors_(static_cast<std::size_t>(experiment_.config().runner.get_int("actors"))) {
  seed_state_ = make_seed_state();
  const fs::path file = scratch_dir / "seed.ho2ckpt";
  ho2::write_checkpoint(file, seed_state_);  // the real writer, file and all
  seed_file_ = read_file(file);
}

ho2::CheckpointState CheckpointTarget::make_seed_state() {
  ho2::Rng rng(7);
  fill_replay(replay_, experiment_.env(), policy_->num_options(), rng);
  // A few learner steps, so the optimizer's state (Adam moments, its step count,
  // the target networks) is not the initial one.
  const int steps = 3;
  for (int i = 0; i < steps; ++i) {
    replay_.sample(4, 4, rng, batch_);
    optimizer_->step(batch_);
  }
  ho2::CheckpointState s;
  s.config_toml = experiment_.config().resolved_toml();
  s.env_steps = 1200;
  s.learner_steps = steps;
  s.episodes = 40;
  s.learn_start = 500;
  s.blowups = 1;
  s.wall_s = 2.5;
  s.learner_rng = rng.state();
  for (std::size_t a = 0; a < actors_; ++a) {
    s.actor_rngs.push_back(rng.split(a).state());
    s.actor_episodes.push_back(static_cast<std::int64_t>(20 + a));
  }
  s.policy = saved(policy_->parameters());
  s.target_policy = saved(target_policy_->parameters());
  std::ostringstream optimizer, replay;
  optimizer_->save(optimizer);
  replay_.save(replay);
  s.optimizer = optimizer.str();
  s.replay = replay.str();
  for (std::int64_t at : {400, 800}) {
    ho2::EvalResult e;
    e.env_steps = at;
    e.return_mean.assign(static_cast<std::size_t>(experiment_.env().num_tasks()), 12.5);
    e.success_rate.assign(e.return_mean.size(), 0.5);
    s.evaluations.push_back(e);
  }
  s.row_stats = {400, 8, 31, 0, 97.0, 3.0};
  for (const ho2::MetricInfo& m : optimizer_->metric_info()) s.metric_sums.emplace_back(m.name, 0.25);
  s.metric_count = steps;
  s.pending_eval = true;
  return s;
}

void CheckpointTarget::restore(const ho2::CheckpointState& s) {
  ho2::check_checkpoint_fits(s, experiment_.env());
  load_archive(policy_->parameters(), s.policy);
  load_archive(target_policy_->parameters(), s.target_policy);
  std::istringstream optimizer(s.optimizer);
  optimizer_->load(optimizer);
  ho2::Rng rng;
  rng.set_state(s.learner_rng);
  for (const auto& state : s.actor_rngs) rng.set_state(state);
  if (!s.replay.empty()) {
    std::istringstream replay(s.replay);
    replay_.load(replay, policy_->num_options());
    // What the learner does next: an accepted replay must sample (it follows the
    // stored flags and episode ends without checking them again).
    if (replay_.transitions() > 0) {
      ho2::Rng sampling(1);
      replay_.sample(4, 16, sampling, batch_);
    }
  }
}

Outcome CheckpointTarget::run_file(std::string_view bytes) {
  return outcome_of([&] { restore(ho2::parse_checkpoint(bytes, "hostile.ho2ckpt")); });
}

Outcome CheckpointTarget::run_payload(std::string_view payload) { return run_file(seal_checkpoint(payload)); }

// ---------------------------------------------------------------- plugin manifests

namespace {

constexpr std::uint16_t kNullText = 0xFFFF;

void put_text(std::string& out, const char* s) {
  if (s == nullptr) return put(out, kNullText);
  const auto length = static_cast<std::uint16_t>(std::min<std::size_t>(std::strlen(s), kNullText - 1));
  put(out, length);
  out.append(s, length);
}

// Reads what is there; past the end every field reads as zero.
class TolerantReader {
 public:
  explicit TolerantReader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  T pod() {
    T v{};
    const std::size_t n = std::min(sizeof v, remaining());
    std::memcpy(&v, bytes_.data() + pos_, n);
    pos_ += n;
    return v;
  }
  // Stored in `texts`, whose elements never move; nullptr for the null marker.
  const char* text(std::deque<std::string>& texts) {
    const auto length = pod<std::uint16_t>();
    if (length == kNullText) return nullptr;
    const std::size_t n = std::min<std::size_t>(length, remaining());
    texts.emplace_back(bytes_.substr(pos_, n));
    pos_ += n;
    return texts.back().c_str();
  }
  bool exhausted() const { return remaining() == 0; }

 private:
  std::size_t remaining() const { return bytes_.size() - pos_; }
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

// A manifest decoded from bytes, its pointers into storage of its own.
class DecodedManifest {
 public:
  explicit DecodedManifest(std::string_view bytes) {
    TolerantReader in(bytes);
    manifest_.magic = in.pod<std::uint32_t>();
    manifest_.abi_version = in.pod<std::uint32_t>();
    manifest_.num_plugins = in.pod<std::uint32_t>();
    const bool has_descriptors = in.pod<std::uint8_t>() != 0;
    manifest_.build = in.pod<ho2::BuildFingerprint>();
    manifest_.framework_version = in.text(texts_);
    if (!has_descriptors) return;
    const std::uint32_t stored = std::min(manifest_.num_plugins, ho2::kMaxPluginsPerLibrary);
    descriptors_ = std::make_unique<ho2::PluginDescriptor[]>(stored);
    manifest_.plugins = descriptors_.get();
    for (std::uint32_t i = 0; i < stored && !in.exhausted(); ++i) descriptors_[i] = descriptor(in);
  }
  const ho2::PluginManifest& manifest() const { return manifest_; }

 private:
  ho2::PluginDescriptor descriptor(TolerantReader& in) {
    ho2::PluginDescriptor d{};
    d.kind = static_cast<ho2::PluginKind>(in.pod<std::uint32_t>());
    d.name = in.text(texts_);
    d.version = in.text(texts_);
    d.description = in.text(texts_);
    d.num_settings = in.pod<std::uint32_t>();
    if (in.pod<std::uint8_t>() == 0) return d;
    const std::uint32_t stored = std::min(d.num_settings, ho2::kMaxSettingsPerPlugin);
    auto& table = settings_.emplace_back(std::make_unique<ho2::SettingSpec[]>(stored));
    d.settings = table.get();
    for (std::uint32_t i = 0; i < stored && !in.exhausted(); ++i) {
      ho2::SettingSpec& s = table[i];
      s.type = static_cast<ho2::SettingType>(in.pod<std::uint32_t>());
      s.min = in.pod<double>();
      s.max = in.pod<double>();
      s.name = in.text(texts_);
      s.default_toml = in.text(texts_);
      s.meaning = in.text(texts_);
      s.choices = in.text(texts_);
    }
    return d;
  }

  std::deque<std::string> texts_;
  std::unique_ptr<ho2::PluginDescriptor[]> descriptors_;
  std::vector<std::unique_ptr<ho2::SettingSpec[]>> settings_;
  ho2::PluginManifest manifest_{};
};

}  // namespace

std::string encode_manifest(const ho2::PluginManifest& m) {
  std::string out;
  put(out, m.magic);
  put(out, m.abi_version);
  put(out, m.num_plugins);
  put(out, static_cast<std::uint8_t>(m.plugins != nullptr));
  put(out, m.build);
  put_text(out, m.framework_version);
  for (std::uint32_t i = 0; m.plugins != nullptr && i < m.num_plugins; ++i) {
    const ho2::PluginDescriptor& d = m.plugins[i];
    put(out, static_cast<std::uint32_t>(d.kind));
    put_text(out, d.name);
    put_text(out, d.version);
    put_text(out, d.description);
    put(out, d.num_settings);
    put(out, static_cast<std::uint8_t>(d.settings != nullptr));
    for (std::uint32_t k = 0; d.settings != nullptr && k < d.num_settings; ++k) {
      const ho2::SettingSpec& s = d.settings[k];
      put(out, static_cast<std::uint32_t>(s.type));
      put(out, s.min);
      put(out, s.max);
      for (const char* text : {s.name, s.default_toml, s.meaning, s.choices}) put_text(out, text);
    }
  }
  return out;
}

std::vector<std::string> plugin_manifests(const fs::path& plugin_dir) {
  std::vector<fs::path> files;
  for (const auto& f : fs::directory_iterator(plugin_dir))
    if (f.path().filename().string().rfind("libho2_", 0) == 0 && f.path().extension() == ".so") files.push_back(f.path());
  std::sort(files.begin(), files.end());
  std::vector<std::string> manifests;
  for (const fs::path& file : files) {
    const boost::dll::shared_library library(file, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
    manifests.push_back(encode_manifest(library.get_alias<const ho2::PluginManifest>(ho2::kManifestSymbol)));
  }
  return manifests;
}

Outcome ManifestTarget::run(std::string_view bytes) const {
  const DecodedManifest decoded(bytes);
  return outcome_of([&] { ho2::read_manifest(decoded.manifest(), "hostile-manifest.so"); });
}

}  // namespace ho2_hardening
