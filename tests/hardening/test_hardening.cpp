// Hostile and corrupt input: each reader of untrusted bytes (experiment files with
// --set strings, checkpoints with everything a resume restores, plugin manifests)
// gets 10,000 deterministic mutations of the project's own files. Every input must
// be accepted or rejected with an ho2::Error that has a message; anything else (an
// exception of another type, a crash, a sanitizer report) fails, and so does an
// input that takes more than a second of CPU time (a watchdog ends the test when one
// runs for a minute). The counts go to the test output.
//
// HO2_HARDENING_INPUTS and HO2_HARDENING_SEED override the count and the random seed (a
// longer local run); a failing input is saved under the build folder's
// tests/hardening/failures/ for the fuzz targets to replay. The starting inputs go
// to tests/hardening/corpus/<reader>/, the fuzz targets' starting corpus.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "harness.hpp"
#include "mutator.hpp"

namespace fs = std::filesystem;
using namespace ho2_hardening;

namespace {

using Clock = std::chrono::steady_clock;
// Of the calling thread's CPU time, so a busy machine that preempts the test does
// not make an input slow; the watchdog's wall clock catches inputs that block.
constexpr auto kMaxInputTime = std::chrono::seconds(1);
// Past this an input is taken to hang: the watchdog names it and ends the test.
constexpr auto kHangTime = std::chrono::seconds(60);

std::uint64_t env_number(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v ? std::strtoull(v, nullptr, 10) : fallback;
}
std::size_t input_count() { return static_cast<std::size_t>(env_number("HO2_HARDENING_INPUTS", 10000)); }
std::uint64_t seed_for(std::uint64_t reader) { return env_number("HO2_HARDENING_SEED", 20240518) * 31 + reader; }

const fs::path kOutDir = fs::path(HO2_BINARY_DIR) / "tests" / "hardening";

void write_bytes(const fs::path& file, std::string_view bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Ends the process when one input runs past kHangTime: a hang would otherwise
// only show as ctest's timeout, without saying which input.
class HangWatchdog {
 public:
  explicit HangWatchdog(const char* reader) : reader_(reader), thread_([this](std::stop_token stop) { watch(stop); }) {}
  void begin(std::size_t index) {
    index_ = index;
    started_ns_ = Clock::now().time_since_epoch().count();
  }
  void end() { started_ns_ = 0; }

 private:
  void watch(const std::stop_token& stop) {
    while (!stop.stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const auto started = started_ns_.load();
      if (started != 0 && Clock::now().time_since_epoch().count() - started > Clock::duration(kHangTime).count()) {
        std::fprintf(stderr, "%s: input %zu runs longer than %lld s: taken to hang\n", reader_, index_.load(),
                     static_cast<long long>(kHangTime.count()));
        std::_Exit(1);
      }
    }
  }
  const char* reader_;
  std::atomic<std::size_t> index_{0};
  std::atomic<Clock::rep> started_ns_{0};
  std::jthread thread_;
};

// What the inputs of one reader did: accepted, or rejected by error type.
class Tally {
 public:
  explicit Tally(const char* reader) : reader_(reader), watchdog_(reader) {}

  // Runs one input (`bytes` is what a failure saves), checks its outcome.
  template <class Run>
  void input(const std::string& bytes, Run&& run) {
    const std::size_t index = inputs_++;
    watchdog_.begin(index);
    const auto start = thread_cpu_time();
    std::string failure;
    try {
      const Outcome outcome = run();
      if (outcome.accepted()) ++accepted_;
      else if (rejected_[outcome.error_type].count++ == 0) rejected_[outcome.error_type].example = outcome.message;
      if (!outcome.accepted() && outcome.message.empty()) failure = outcome.error_type + " without a message";
    } catch (const std::exception& e) {
      failure = "untyped error " + type_name(e) + ": " + std::string(e.what()).substr(0, 2000);
    } catch (...) {
      failure = "an exception that is no std::exception";
    }
    const auto took = thread_cpu_time() - start;
    watchdog_.end();
    if (took > slowest_) {
      slowest_ = took;
      slowest_index_ = index;
    }
    if (took > kMaxInputTime) failure += (failure.empty() ? "" : "; ") + std::string("took more than a second of CPU time");
    if (!failure.empty()) fail(index, bytes, failure);
  }

  void report(const Mutator& mutator) const {
    std::printf("\n%s: %zu mutated inputs, %zu accepted, %zu rejected with a typed error, %zu failed\n", reader_,
                inputs_, accepted_, inputs_ - accepted_ - failed_, failed_);
    for (const auto& [type, r] : rejected_)
      std::printf("  rejected  %-26s %5zu  e.g. %.150s\n", type.c_str(), r.count, one_line(r.example).c_str());
    std::printf("  slowest input: %.1f ms of CPU time (input %zu)\n  mutations applied:",
                std::chrono::duration<double, std::milli>(slowest_).count(), slowest_index_);
    for (Mutation m : kMutations) std::printf(" %s %zu,", mutation_name(m), mutator.applied(m));
    std::printf("\n");
    std::fflush(stdout);
  }

  std::size_t inputs() const { return inputs_; }
  std::size_t failed() const { return failed_; }

 private:
  void fail(std::size_t index, const std::string& bytes, const std::string& what) {
    const fs::path saved = kOutDir / "failures" / (std::string(reader_) + "-" + std::to_string(index) + ".bin");
    write_bytes(saved, bytes);
    ++failed_;
    FAIL_CHECK(reader_ << " input " << index << ": " << what << " (saved as " << saved.string() << ")");
  }

  // A message as one printable line (hostile inputs put any bytes into them).
  static std::string one_line(const std::string& message) {
    std::string out;
    for (char c : message) out += (c >= 0x20 && c < 0x7F) ? c : '?';
    return out;
  }

  struct Rejections {
    std::size_t count = 0;
    std::string example;  // the first message
  };
  static std::chrono::nanoseconds thread_cpu_time() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return std::chrono::seconds(t.tv_sec) + std::chrono::nanoseconds(t.tv_nsec);
  }

  const char* reader_;
  HangWatchdog watchdog_;
  std::size_t inputs_ = 0, accepted_ = 0, failed_ = 0;
  std::map<std::string, Rejections> rejected_;
  std::chrono::nanoseconds slowest_{};
  std::size_t slowest_index_ = 0;
};

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// ---- experiment files ----

// --set strings as users write them, one per framework section and plugin kind.
const std::vector<std::string> kOverrides = {
    "runner.env_steps=5000",        "runner.mode=async",         "runner.tasks=[\"reach_0\"]",
    "runner.learner_threads=1",     "experiment.seed=7",         "experiment.name=\"fuzzed run\"",
    "experiment.output=runs/fuzz",  "simulator.plugin=mujoco",   "simulator.control_dt=0.05",
    "policy.plugin=mixture",        "policy.torso=[32, 32]",     "policy.num_options=4",
    "inference.plugin=limited_switches", "optimizer.gamma=0.99", "optimizer.critic_torso=[64]",
    "transfer.from=runs/pretrain",  "transfer.reuse=[\"options\"]", "plugins.paths=[\"plugins\"]"};

std::vector<std::string> config_corpus() {
  std::vector<fs::path> files;
  for (const auto& f : fs::directory_iterator(fs::path(HO2_SOURCE_DIR) / "configs"))
    if (f.path().extension() == ".toml") files.push_back(f.path());
  std::sort(files.begin(), files.end());
  std::vector<std::string> texts;
  for (const fs::path& f : files) texts.push_back(read_file(f));
  return texts;
}

ConfigInput mutated_config(Mutator& m, const std::vector<std::string>& corpus) {
  ConfigInput input;
  const bool text_mutated = m.chance(0.85);
  input.toml = text_mutated ? m.mutate(corpus) : m.pick(corpus);
  const std::size_t overrides = text_mutated ? m.below(3) : 1 + m.below(3);
  for (std::size_t i = 0; i < overrides; ++i) {
    // When the text is as shipped, every override is mutated.
    const bool mutate = !text_mutated || m.chance(0.5);
    input.overrides.push_back(mutate ? m.mutate(kOverrides) : m.pick(kOverrides));
  }
  return input;
}

}  // namespace

TEST_CASE("experiment files: mutated TOML and --set strings load or fail with an ho2::Error") {
  const std::vector<std::string> corpus = config_corpus();
  REQUIRE(corpus.size() >= 10);
  for (std::size_t i = 0; i < corpus.size(); ++i)
    write_bytes(kOutDir / "corpus" / "config" / ("config-" + std::to_string(i)), corpus[i]);
  write_bytes(kOutDir / "corpus" / "config" / "with-set", join_config_input({corpus.front(), kOverrides}));
  // The name the text claims: relative [plugins] paths resolve against configs/.
  const ConfigTarget target(fs::path(HO2_SOURCE_DIR) / "configs" / "hostile.toml");
  // The point mass's plugins are always built (the others may be missing).
  REQUIRE(target.run({read_file(fs::path(HO2_SOURCE_DIR) / "configs" / "pointmass.toml"), {}}).accepted());

  Mutator mutator(seed_for(1), Format::Text);
  Tally tally("experiment files");
  for (std::size_t i = 0, n = input_count(); i < n; ++i) {
    const ConfigInput input = mutated_config(mutator, corpus);
    tally.input(join_config_input(input), [&] { return target.run(input); });
  }
  tally.report(mutator);
  CHECK(tally.inputs() == input_count());
  CHECK(tally.failed() == 0);
}

TEST_CASE("checkpoints: mutated files, payloads and blobs restore or fail with an ho2::Error") {
  const fs::path scratch = fs::temp_directory_path() / "ho2_test_hardening";
  fs::remove_all(scratch);
  CheckpointTarget target(fs::path(HO2_SOURCE_DIR) / "configs" / "pointmass.toml", scratch);
  const std::string& seed = target.seed_file();
  REQUIRE(target.run_file(seed).accepted());
  write_bytes(kOutDir / "corpus" / "checkpoint" / "seed.ho2ckpt", seed);
  write_bytes(kOutDir / "corpus" / "checkpoint" / "seed-payload", checkpoint_payload(seed));

  const std::vector<std::string> files = {seed};
  const std::vector<std::string> payloads = {std::string(checkpoint_payload(seed))};
  const ho2::CheckpointState& state = target.seed_state();
  // The blobs a resume hands to the policy, optimizer and replay readers.
  using Blob = std::string ho2::CheckpointState::*;
  const std::vector<Blob> blob_fields = {&ho2::CheckpointState::policy, &ho2::CheckpointState::target_policy,
                                         &ho2::CheckpointState::optimizer, &ho2::CheckpointState::replay};
  std::vector<std::string> blobs;
  for (Blob b : blob_fields) blobs.push_back(state.*b);

  Mutator mutator(seed_for(2), Format::Binary);
  Tally tally("checkpoints");
  std::size_t by_mode[3] = {};
  for (std::size_t i = 0, n = input_count(); i < n; ++i) {
    std::string file;
    switch (i % 4) {
      case 0:  // the file itself: most fail the size or checksum check
        file = mutator.mutate(files);
        break;
      case 1:  // the payload, framed again: the parser's counts and counters
        file = seal_checkpoint(mutator.mutate(payloads));
        break;
      default: {  // one blob, written again: the readers behind the parser
        ho2::CheckpointState s = state;
        const std::size_t which = mutator.below(blob_fields.size());
        s.*blob_fields[which] = mutator.mutate(blobs[which], blobs);
        file = ho2::serialize_checkpoint(s);
      }
    }
    ++by_mode[std::min<std::size_t>(i % 4, 2)];
    tally.input(file, [&] { return target.run_file(file); });
  }
  tally.report(mutator);
  std::printf("  inputs by what was mutated: file %zu, payload %zu, blob %zu\n", by_mode[0], by_mode[1], by_mode[2]);
  CHECK(tally.inputs() == input_count());
  CHECK(tally.failed() == 0);
  fs::remove_all(scratch);
}

TEST_CASE("plugin manifests: mutated manifests of the built plugins pass the checks or fail with an ho2::Error") {
  const std::vector<std::string> corpus = plugin_manifests(fs::path(HO2_BINARY_DIR) / "plugins");
  REQUIRE(corpus.size() >= 4);
  const ManifestTarget target;
  for (std::size_t i = 0; i < corpus.size(); ++i) {
    REQUIRE(target.run(corpus[i]).accepted());
    write_bytes(kOutDir / "corpus" / "manifest" / ("manifest-" + std::to_string(i)), corpus[i]);
  }

  Mutator mutator(seed_for(3), Format::Binary);
  Tally tally("plugin manifests");
  for (std::size_t i = 0, n = input_count(); i < n; ++i) {
    const std::string bytes = mutator.mutate(corpus);
    tally.input(bytes, [&] { return target.run(bytes); });
  }
  tally.report(mutator);
  CHECK(tally.inputs() == input_count());
  CHECK(tally.failed() == 0);
}
