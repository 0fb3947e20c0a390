#include "ho2/runtime/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include "ho2/errors.hpp"
#include "ho2/runtime/atomic_file.hpp"
#include "byte_codec.hpp"

namespace ho2 {
namespace {

constexpr char kMagic[8] = {'H', 'O', '2', 'C', 'K', 'P', 'T', '\0'};

using Writer = ByteWriter;
using Reader = ByteReader<CheckpointError>;

std::vector<EvalResult> read_evaluations(Reader& r, const std::string& name) {
  std::vector<EvalResult> evaluations(r.count(2 * sizeof(std::uint64_t), "evaluations"));
  for (EvalResult& e : evaluations) {
    e.env_steps = r.counter("evaluation env_steps");
    const std::size_t tasks = r.count(2 * sizeof(double), "evaluation tasks");
    if (&e != &evaluations.front() && tasks != evaluations.front().return_mean.size())
      throw CheckpointError(name + ": checkpoint is corrupt (evaluations of different numbers of tasks)");
    e.return_mean.resize(tasks);
    e.success_rate.resize(tasks);
    for (std::size_t k = 0; k < tasks; ++k) {
      e.return_mean[k] = r.pod<double>();
      e.success_rate[k] = r.pod<double>();
    }
  }
  return evaluations;
}

}  // namespace

std::string serialize_checkpoint(const CheckpointState& s) {
  Writer w;
  w.bytes(s.config_toml);
  for (std::int64_t v : {s.env_steps, s.learner_steps, s.episodes, s.learn_start, s.blowups}) w.pod(v);
  w.pod(s.wall_s);
  w.pod(s.learner_rng);
  w.pod(static_cast<std::uint64_t>(s.actor_rngs.size()));
  for (std::size_t i = 0; i < s.actor_rngs.size(); ++i) {
    w.pod(s.actor_rngs[i]);
    w.pod(s.actor_episodes[i]);
  }
  w.bytes(s.policy);
  w.bytes(s.target_policy);
  w.bytes(s.optimizer);
  w.bytes(s.replay);
  w.bytes(s.observation_moments);
  w.bytes(s.policy_observation_moments);
  w.pod(static_cast<std::uint64_t>(s.evaluations.size()));
  for (const auto& e : s.evaluations) {
    w.pod(e.env_steps);
    w.pod(static_cast<std::uint64_t>(e.return_mean.size()));
    for (std::size_t k = 0; k < e.return_mean.size(); ++k) {
      w.pod(e.return_mean[k]);
      w.pod(e.success_rate[k]);
    }
  }
  for (std::int64_t v : {s.row_stats.steps, s.row_stats.episodes, s.row_stats.option_changes, s.row_stats.blowups}) w.pod(v);
  w.pod(s.row_stats.return_sum);
  w.pod(s.row_stats.success_sum);
  w.pod(static_cast<std::uint64_t>(s.metric_sums.size()));
  for (const auto& [k, v] : s.metric_sums) {
    w.bytes(k);
    w.pod(v);
  }
  w.pod(s.metric_count);
  w.pod(static_cast<std::uint8_t>(s.pending_eval));
  return seal_checkpoint_payload(w.str());
}

std::string seal_checkpoint_payload(std::string_view payload) {
  Writer file_data;
  file_data.str().append(kMagic, sizeof kMagic);
  file_data.pod(kCheckpointVersion);
  file_data.pod(static_cast<std::uint64_t>(payload.size()));
  file_data.str() += payload;
  file_data.pod(fnv1a(payload));
  return std::move(file_data.str());
}

void write_checkpoint(const std::filesystem::path& file, const CheckpointState& state) {
  std::filesystem::create_directories(file.parent_path());
  write_file_atomically(file, serialize_checkpoint(state));
}

CheckpointState read_checkpoint(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(name + ": cannot open checkpoint");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_checkpoint(data, name);
}

CheckpointState parse_checkpoint(std::string_view data, const std::string& name) {
  Reader header(data, name, "checkpoint");
  char magic[sizeof kMagic];
  for (char& c : magic) {
    if (data.size() < sizeof kMagic) throw CheckpointError(name + ": not an ho2 checkpoint (file too short)");
    c = header.pod<char>();
  }
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) throw CheckpointError(name + ": not an ho2 checkpoint");
  const auto version = header.pod<std::uint32_t>();
  if (version != kCheckpointVersion)
    throw CheckpointError(name + ": checkpoint format version " + std::to_string(version) + ", this build reads version " +
                          std::to_string(kCheckpointVersion));
  const auto size = header.pod<std::uint64_t>();
  const std::size_t offset = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
  // Compared without adding to `size`, which a corrupt header can make overflow.
  if (data.size() < offset + sizeof(std::uint64_t) || size != data.size() - offset - sizeof(std::uint64_t))
    throw CheckpointError(name + ": checkpoint is truncated (" + std::to_string(data.size()) + " bytes, the header says " +
                          std::to_string(size) + " bytes of payload)");
  const std::string_view payload(data.data() + offset, size);
  std::uint64_t stored;
  std::memcpy(&stored, data.data() + offset + size, sizeof stored);
  if (stored != fnv1a(payload)) throw CheckpointError(name + ": checkpoint is corrupt (checksum mismatch)");

  Reader r(payload, name, "checkpoint");
  CheckpointState s;
  s.config_toml = r.bytes();
  s.env_steps = r.counter("env_steps");
  s.learner_steps = r.counter("learner_steps");
  s.episodes = r.counter("episodes");
  s.learn_start = r.pod<std::int64_t>();
  if (s.learn_start < -1 || s.learn_start > kMaxCounter)
    throw CheckpointError(name + ": checkpoint is corrupt (learn_start = " + std::to_string(s.learn_start) + ")");
  s.blowups = r.counter("blowups");
  s.wall_s = r.pod<double>();
  if (!(s.wall_s >= 0 && s.wall_s <= static_cast<double>(kMaxCounter)))
    throw CheckpointError(name + ": checkpoint is corrupt (wall time " + std::to_string(s.wall_s) + " s)");
  s.learner_rng = r.rng_state("learner");
  const std::size_t actors = r.count(sizeof(std::array<std::uint64_t, 4>) + sizeof(std::int64_t), "actors");
  for (std::size_t i = 0; i < actors; ++i) {
    s.actor_rngs.push_back(r.rng_state("actor"));
    s.actor_episodes.push_back(r.counter("actor episodes"));
  }
  s.policy = r.bytes();
  s.target_policy = r.bytes();
  s.optimizer = r.bytes();
  s.replay = r.bytes();
  s.observation_moments = r.bytes();
  s.policy_observation_moments = r.bytes();
  s.evaluations = read_evaluations(r, name);
  s.row_stats.steps = r.counter("row steps");
  s.row_stats.episodes = r.counter("row episodes");
  s.row_stats.option_changes = r.counter("row option changes");
  s.row_stats.blowups = r.counter("row blowups");
  s.row_stats.return_sum = r.pod<double>();
  s.row_stats.success_sum = r.pod<double>();
  const std::size_t sums = r.count(sizeof(std::uint64_t) + sizeof(double), "metric sums");
  for (std::size_t i = 0; i < sums; ++i) {
    std::string k = r.bytes();
    s.metric_sums.emplace_back(std::move(k), r.pod<double>());
  }
  s.metric_count = r.counter("metric count");
  s.pending_eval = r.pod<std::uint8_t>() != 0;
  if (s.pending_eval && s.evaluations.empty())
    throw CheckpointError(name + ": checkpoint is corrupt (an evaluation to log, but none stored)");
  if (!r.done()) throw CheckpointError(name + ": checkpoint has trailing data");
  return s;
}

void check_checkpoint_fits(const CheckpointState& state, const EnvSpec& env) {
  for (const EvalResult& e : state.evaluations)
    if (e.return_mean.size() != static_cast<std::size_t>(env.num_tasks()))
      throw CheckpointError("the checkpoint's evaluations have " + std::to_string(e.return_mean.size()) +
                            " tasks, the experiment " + std::to_string(env.num_tasks()));
}

std::filesystem::path checkpoint_path(const std::filesystem::path& run_dir, std::int64_t env_steps) {
  char name[64];
  std::snprintf(name, sizeof name, "ckpt-%012lld.ho2ckpt", static_cast<long long>(env_steps));
  return run_dir / "checkpoints" / name;
}

std::optional<std::filesystem::path> latest_checkpoint(const std::filesystem::path& run_or_file) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(run_or_file, ec)) return run_or_file;
  std::optional<std::filesystem::path> best;
  const auto dir = run_or_file / "checkpoints";
  if (!std::filesystem::is_directory(dir, ec)) return best;
  for (const auto& f : std::filesystem::directory_iterator(dir, ec))
    if (f.path().extension() == ".ho2ckpt" && (!best || f.path().filename() > best->filename())) best = f.path();
  return best;
}

}  // namespace ho2
