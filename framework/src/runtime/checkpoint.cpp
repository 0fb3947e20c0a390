#include "ho2/runtime/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>

#include "ho2/errors.hpp"
#include "ho2/runtime/atomic_file.hpp"

namespace ho2 {
namespace {

constexpr char kMagic[8] = {'H', 'O', '2', 'C', 'K', 'P', 'T', '\0'};

std::uint64_t fnv1a(std::string_view data) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  template <class T>
  void pod(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void bytes(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    out_ += s;
  }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(std::string_view data, const std::string& file) : data_(data), file_(file) {}
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof v);
    pos_ += sizeof v;
    return v;
  }
  std::string bytes() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  bool done() const { return pos_ == data_.size(); }

 private:
  void need(std::uint64_t n) const {
    if (n > data_.size() - pos_) throw CheckpointError(file_ + ": checkpoint payload ends early");
  }
  std::string_view data_;
  std::string file_;
  std::size_t pos_ = 0;
};

}  // namespace

void write_checkpoint(const std::filesystem::path& file, const CheckpointState& s) {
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
  Writer file_data;
  file_data.str().append(kMagic, sizeof kMagic);
  file_data.pod(kCheckpointVersion);
  file_data.pod(static_cast<std::uint64_t>(w.str().size()));
  file_data.str() += w.str();
  file_data.pod(fnv1a(w.str()));
  std::filesystem::create_directories(file.parent_path());
  write_file_atomically(file, file_data.str());
}

CheckpointState read_checkpoint(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(name + ": cannot open checkpoint");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Reader header(data, name);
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
  if (data.size() != offset + size + sizeof(std::uint64_t))
    throw CheckpointError(name + ": checkpoint is truncated (" + std::to_string(data.size()) + " bytes, expected " +
                          std::to_string(offset + size + sizeof(std::uint64_t)) + ")");
  const std::string_view payload(data.data() + offset, size);
  std::uint64_t stored;
  std::memcpy(&stored, data.data() + offset + size, sizeof stored);
  if (stored != fnv1a(payload)) throw CheckpointError(name + ": checkpoint is corrupt (checksum mismatch)");

  Reader r(payload, name);
  CheckpointState s;
  s.config_toml = r.bytes();
  s.env_steps = r.pod<std::int64_t>();
  s.learner_steps = r.pod<std::int64_t>();
  s.episodes = r.pod<std::int64_t>();
  s.learn_start = r.pod<std::int64_t>();
  s.blowups = r.pod<std::int64_t>();
  s.wall_s = r.pod<double>();
  s.learner_rng = r.pod<std::array<std::uint64_t, 4>>();
  const auto actors = r.pod<std::uint64_t>();
  for (std::uint64_t i = 0; i < actors; ++i) {
    s.actor_rngs.push_back(r.pod<std::array<std::uint64_t, 4>>());
    s.actor_episodes.push_back(r.pod<std::int64_t>());
  }
  s.policy = r.bytes();
  s.target_policy = r.bytes();
  s.optimizer = r.bytes();
  s.replay = r.bytes();
  const auto evals = r.pod<std::uint64_t>();
  for (std::uint64_t i = 0; i < evals; ++i) {
    EvalResult e;
    e.env_steps = r.pod<std::int64_t>();
    const auto tasks = r.pod<std::uint64_t>();
    for (std::uint64_t k = 0; k < tasks; ++k) {
      e.return_mean.push_back(r.pod<double>());
      e.success_rate.push_back(r.pod<double>());
    }
    s.evaluations.push_back(std::move(e));
  }
  s.row_stats.steps = r.pod<std::int64_t>();
  s.row_stats.episodes = r.pod<std::int64_t>();
  s.row_stats.option_changes = r.pod<std::int64_t>();
  s.row_stats.blowups = r.pod<std::int64_t>();
  s.row_stats.return_sum = r.pod<double>();
  s.row_stats.success_sum = r.pod<double>();
  const auto sums = r.pod<std::uint64_t>();
  for (std::uint64_t i = 0; i < sums; ++i) {
    std::string k = r.bytes();
    s.metric_sums.emplace_back(std::move(k), r.pod<double>());
  }
  s.metric_count = r.pod<std::int64_t>();
  s.pending_eval = r.pod<std::uint8_t>() != 0;
  if (!r.done()) throw CheckpointError(name + ": checkpoint has trailing data");
  return s;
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
