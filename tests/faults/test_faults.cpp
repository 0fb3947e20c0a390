// Misbehaving plugins (docs/reliability.md), in sync and async mode: a simulator that
// throws, hangs or returns NaN, an optimizer whose loss or parameters turn NaN, that
// throws or hangs, and a checkpoint written onto a full disk. Each ends the run with a
// message naming the plugin, the place and the step (`ho2 train`: exit 1), or, for
// NaN data from a simulator, ends the episode as a blow-up; the newest checkpoint is
// whole, loads, and holds no NaN. Runs in-process where the run ends by an exception,
// as `ho2 train` subprocesses where the process ends (a hang) or a limit is set.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../runtime/metrics_csv.hpp"
#include "ho2/ad/parameter_set.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/errors.hpp"
#include "ho2/experiment_config.hpp"
#include "ho2/runtime/atomic_file.hpp"
#include "ho2/runtime/checkpoint.hpp"
#include "ho2/runtime/experiment.hpp"
#include "ho2/runtime/replay.hpp"
#include "ho2/runtime/trainer.hpp"

namespace fs = std::filesystem;
using namespace ho2;

namespace {

// A 1-D simulator with 10-step episodes, the template's linear policy, a weight-decay
// optimizer: every run is a second or less. Checkpoints every 20 env steps.
const std::string kExperiment = R"(
[experiment]
name = "faults"
seed = 5

[plugins]
paths = [")" HO2_TEST_PLUGIN_DIR R"("]

[simulator]
plugin = "faulty"
max_episode_steps = 10

[policy]
plugin = "template_policy"

[inference]
plugin = "template_inference"

[optimizer]
plugin = "faulty_optimizer"

[runner]
mode = "sync"
env_steps = 200
min_replay = 30
replay_capacity = 2000
batch_size = 4
segment_length = 4
learner_steps_per_env_step = 0.5
eval_every = 100000
eval_episodes = 1
log_every = 50
checkpoint_every = 20
learner_threads = 1
)";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ho2_test_faults_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

ExperimentConfig config(const std::vector<std::string>& overrides) {
  return load_experiment_text(kExperiment, fs::temp_directory_path() / "ho2_test_faults.toml", overrides);
}

// Trains and returns the message of the PluginFault the run must end with.
std::string fault_of(const std::vector<std::string>& overrides, const fs::path& dir) {
  try {
    train(config(overrides), dir);
  } catch (const PluginFault& e) {
    return e.what();
  }
  FAIL("the run ended without a PluginFault");
  return {};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void check_finite(ParameterSet& params, const std::string& blob, const char* what) {
  std::istringstream in(blob);
  load_parameters(params, in);
  for (const auto& p : params) {
    INFO(what << " parameter " << p.name);
    CHECK(p.value.allFinite());
  }
}

// The newest checkpoint of `dir`: whole (it reads), its policies and replay load into
// the experiment and hold finite numbers only.
CheckpointState check_newest_checkpoint(const fs::path& dir, const ExperimentConfig& cfg) {
  const auto file = latest_checkpoint(dir);
  REQUIRE(file.has_value());
  const CheckpointState state = read_checkpoint(*file);
  const Experiment experiment(cfg);
  auto policy = experiment.make_policy();
  check_finite(policy->parameters(), state.policy, "policy");
  check_finite(policy->parameters(), state.target_policy, "target policy");
  if (!state.replay.empty()) {
    ReplayBuffer replay(experiment.env(), cfg.runner.get_int("replay_capacity"));
    std::istringstream in(state.replay);
    replay.load(in);
    REQUIRE(replay.transitions() > 0);
    // 64 x 64 segments from at most a few hundred stored steps: every step is seen.
    Rng rng(1);
    SegmentBatch batch;
    for (int i = 0; i < 64; ++i) {
      replay.sample(4, 64, rng, batch);
      REQUIRE(batch.observations.allFinite());
      REQUIRE(batch.rewards.allFinite());
    }
  }
  return state;
}

// Every number in metrics.csv is finite; returns the last row's `column`.
double check_metrics_finite(const fs::path& dir, const std::string& column) {
  const auto table = ho2_test::read_csv(dir / "metrics.csv");
  REQUIRE(table.size() >= 2);
  for (std::size_t r = 1; r < table.size(); ++r)
    for (const std::string& cell : table[r])
      if (!cell.empty()) CHECK_MESSAGE(std::isfinite(std::stod(cell)), "metrics.csv row " << r << ": " << cell);
  const auto& header = table.front();
  const auto at = std::find(header.begin(), header.end(), column);
  REQUIRE(at != header.end());
  return std::stod(table.back()[static_cast<std::size_t>(at - header.begin())]);
}

// ---- `ho2 train` as a subprocess ----
struct Outcome {
  int status = -1;  // exit status; 128 + signal when killed; -1 when it outlived the wait
  std::string err;
  double seconds = 0;
};

std::string read_file(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs `ho2 train <dir>/faults.toml --out <dir>/run --set ...`, with stdout and stderr
// in files of `dir`; with `file_size_limit` > 0 under RLIMIT_FSIZE of that many bytes,
// SIGXFSZ ignored (so a write past it fails with EFBIG, as on a full disk). Killed
// after 60 s.
Outcome run_ho2_train(const fs::path& dir, const std::vector<std::string>& overrides, rlim_t file_size_limit = 0) {
  const fs::path toml = dir / "faults.toml", out = dir / "stdout.txt", err = dir / "stderr.txt";
  std::ofstream(toml) << kExperiment;
  std::vector<std::string> args = {HO2_CLI, "train", toml.string(), "--out", (dir / "run").string()};
  for (const std::string& o : overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {  // only async-signal-safe calls until exec
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || dup2(o, STDOUT_FILENO) < 0 || dup2(e, STDERR_FILENO) < 0) _exit(126);
    if (file_size_limit > 0) {
      const rlimit limit{file_size_limit, file_size_limit};
      if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(126);
      signal(SIGXFSZ, SIG_IGN);  // kept across exec
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  Outcome outcome;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(60)) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      outcome.err = read_file(err);
      return outcome;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  outcome.err = read_file(err);
  return outcome;
}

}  // namespace

TEST_CASE("a simulator that throws in step ends the run, naming it, the actor and the env step") {
  SUBCASE("sync") {
    const fs::path dir = fresh_dir("throw_sync");
    const std::string message = fault_of({"simulator.fault=throw", "simulator.fault_every=55"}, dir);
    INFO(message);
    CHECK(contains(message, "actor 0 at env step 55: simulator plugin 'faulty' threw in step: faulty: injected failure"));
    CHECK(contains(message, "its newest checkpoint is " + checkpoint_path(dir, 40).string()));
    const CheckpointState state = check_newest_checkpoint(dir, config({}));
    CHECK(state.env_steps == 40);
    // The newest checkpoint resumes, with the fault switched off, to the end.
    const ExperimentConfig fixed = load_experiment_text(state.config_toml, dir / "config.toml", {"simulator.fault=none"});
    CHECK(train(fixed, dir, state).env_steps == 200);
  }
  SUBCASE("async, two actors") {
    const fs::path dir = fresh_dir("throw_async");
    const std::vector<std::string> overrides = {"runner.mode=async", "runner.actors=2", "simulator.fault=throw",
                                                "simulator.fault_every=60", "simulator.step_seconds=0.005"};
    const std::string message = fault_of(overrides, dir);
    INFO(message);
    CHECK(contains(message, "simulator plugin 'faulty' threw in step: faulty: injected failure at step 60"));
    CHECK((contains(message, "actor 0 at env step ") || contains(message, "actor 1 at env step ")));
    CHECK(check_newest_checkpoint(dir, config(overrides)).env_steps <= 120);
  }
}

TEST_CASE("NaN rewards or observations from a simulator end the episode as a blow-up, never reaching the replay") {
  SUBCASE("sync") {
    for (const std::string fault : {"nan_reward", "nan_observation"}) {
      INFO(fault);
      const fs::path dir = fresh_dir("sync_" + fault);
      // Every 25th step of each instance: the actor's 200 steps hold 8; the evaluations
      // (10 steps each at 50, 100, 150, 200) meet one, which ends that episode early.
      const std::vector<std::string> overrides = {"simulator.fault=" + fault, "simulator.fault_every=25",
                                                  "runner.eval_every=50", "runner.checkpoint_replay=true"};
      const TrainSummary s = train(config(overrides), dir);
      CHECK(s.env_steps == 200);
      CHECK(s.learner_steps > 0);
      CHECK(check_metrics_finite(dir, "blowups") == 8);
      check_newest_checkpoint(dir, config(overrides));
    }
  }
  SUBCASE("a non-finite first observation") {
    const fs::path dir = fresh_dir("sync_nan_reset");
    const std::vector<std::string> overrides = {"simulator.fault=nan_reset", "simulator.fault_every=3",
                                                "runner.checkpoint_replay=true"};
    CHECK(train(config(overrides), dir).env_steps == 200);
    CHECK(check_metrics_finite(dir, "blowups") >= 5);
    check_newest_checkpoint(dir, config(overrides));
  }
  SUBCASE("async, two actors") {
    const fs::path dir = fresh_dir("async_nan_observation");
    const std::vector<std::string> overrides = {"runner.mode=async", "runner.actors=2", "simulator.fault=nan_observation",
                                                "simulator.fault_every=7", "runner.checkpoint_replay=true"};
    CHECK(train(config(overrides), dir).env_steps == 200);
    CHECK(check_metrics_finite(dir, "blowups") >= 20);
    check_newest_checkpoint(dir, config(overrides));
  }
}

TEST_CASE("an optimizer whose loss or parameters turn NaN ends the run before a checkpoint holds them") {
  // Learning starts at env step 30 (min_replay) with 0.5 learner steps per env step:
  // learner step 20 comes at env step 70, after the checkpoint at 60.
  SUBCASE("a NaN loss, sync and async") {
    for (const std::string mode : {"sync", "async"}) {
      INFO(mode);
      const fs::path dir = fresh_dir("nan_loss_" + mode);
      const std::vector<std::string> overrides = {"runner.mode=" + mode, "optimizer.fault=nan_loss",
                                                  "optimizer.fault_step=20", "simulator.step_seconds=0.005"};
      const std::string message = fault_of(overrides, dir);
      INFO(message);
      CHECK(contains(message, "the learner at learner step 20: optimizer plugin 'faulty_optimizer' returned loss = nan"));
      const CheckpointState state = check_newest_checkpoint(dir, config(overrides));
      CHECK(state.learner_steps < 20);
    }
  }
  SUBCASE("a NaN parameter, the loss finite") {
    const fs::path dir = fresh_dir("nan_parameter");
    const std::string message = fault_of({"optimizer.fault=nan_parameter", "optimizer.fault_step=20"}, dir);
    INFO(message);
    CHECK(contains(message, "the learner at learner step 20: optimizer plugin 'faulty_optimizer' left the policy "
                            "parameter 'mean.weight' non-finite"));
    CHECK(check_newest_checkpoint(dir, config({})).env_steps == 60);
  }
  SUBCASE("an optimizer that throws, async") {
    const fs::path dir = fresh_dir("optimizer_throw");
    const std::string message =
        fault_of({"runner.mode=async", "optimizer.fault=throw", "optimizer.fault_step=5"}, dir);
    INFO(message);
    CHECK(contains(message, "the learner at learner step 5: optimizer plugin 'faulty_optimizer' threw in step: "
                            "faulty_optimizer: injected failure"));
  }
}

TEST_CASE("a simulator that throws during an evaluation ends the run") {
  // 5-step episodes; the evaluation at env step 10 runs 10 episodes on an instance of
  // its own, whose 30th step (episode 5, step 4) throws; the actor's never gets there.
  const std::vector<std::string> common = {"simulator.fault=throw", "simulator.fault_every=30",
                                           "simulator.max_episode_steps=5", "runner.eval_every=10",
                                           "runner.eval_episodes=10"};
  SUBCASE("sync") {
    const fs::path dir = fresh_dir("eval_throw_sync");
    auto overrides = common;
    overrides.push_back("runner.checkpoint_every=5");
    const std::string message = fault_of(overrides, dir);
    INFO(message);
    CHECK(contains(message, "the evaluation at env step 10 (task 'reach', episode 5, step 4): simulator plugin "
                            "'faulty' threw in step"));
    CHECK(check_newest_checkpoint(dir, config(overrides)).env_steps == 5);
  }
  SUBCASE("async: the actor and learner threads stop") {
    const fs::path dir = fresh_dir("eval_throw_async");
    auto overrides = common;
    overrides.insert(overrides.end(), {"runner.mode=async", "runner.env_steps=20"});
    const std::string message = fault_of(overrides, dir);
    INFO(message);
    CHECK(contains(message, "(task 'reach', episode 5, step 4): simulator plugin 'faulty' threw in step"));
  }
}

TEST_CASE("ho2 train: a throwing simulator exits 1 with the message") {
  const fs::path dir = fresh_dir("cli_throw");
  const Outcome r = run_ho2_train(dir, {"simulator.fault=throw", "simulator.fault_every=55"});
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(contains(r.err, "error: actor 0 at env step 55: simulator plugin 'faulty' threw in step"));
  check_newest_checkpoint(dir / "run", config({}));
}

TEST_CASE("a step that hangs is ended by the watchdog (runner.step_timeout_s): exit 1, the checkpoints whole") {
  struct Case {
    std::string name;
    std::vector<std::string> overrides;
    std::string report;
  };
  const std::vector<Case> cases = {
      {"simulator_sync",
       {"simulator.fault=hang", "simulator.fault_every=55"},
       "actor 0 at env step 55: its step (simulator plugin 'faulty', policy plugin 'template_policy', inference "
       "plugin 'template_inference') has not returned after "},
      {"simulator_async",
       {"runner.mode=async", "simulator.fault=hang", "simulator.fault_every=100", "simulator.step_seconds=0.005"},
       "actor 0 at env step 100: its step (simulator plugin 'faulty'"},
      {"optimizer_async",
       {"runner.mode=async", "optimizer.fault=hang", "optimizer.fault_step=20", "simulator.step_seconds=0.005"},
       "the learner at learner step 20: the step of optimizer plugin 'faulty_optimizer' has not returned after "},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const fs::path dir = fresh_dir("hang_" + c.name);
    auto overrides = c.overrides;
    overrides.push_back("runner.step_timeout_s=0.5");
    const Outcome r = run_ho2_train(dir, overrides);
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK(r.seconds < 20);
    CHECK(contains(r.err, "error: " + c.report));
    CHECK(contains(r.err, "(runner.step_timeout_s = 0.5); the run has ended; its newest checkpoint is "));
    check_newest_checkpoint(dir / "run", config(overrides));
  }
}

TEST_CASE("a checkpoint that does not fit on the disk ends the run and leaves the one before it whole") {
  SUBCASE("write_file_atomically onto a full disk (ENOSPC) keeps the file it was to replace") {
    if (!fs::exists("/dev/full")) return;
    const fs::path dir = fresh_dir("enospc");
    const fs::path file = dir / "state";
    write_file_atomically(file, "old");
    // The temporary file is /dev/full, which refuses every byte with ENOSPC.
    fs::create_symlink("/dev/full", dir / "state.tmp");
    std::string message;
    try {
      write_file_atomically(file, "new content");
    } catch (const WriteError& e) {
      message = e.what();
    }
    INFO(message);
    CHECK(contains(message, "cannot write " + file.string() + ": No space left on device"));
    CHECK(read_file(file) == "old");
    CHECK_FALSE(fs::exists(fs::symlink_status(dir / "state.tmp")));
  }
  SUBCASE("ho2 train under RLIMIT_FSIZE") {
    // Each evaluation adds to the checkpoint, so they grow: a limit between the sizes
    // of the checkpoints at 200 and 300 env steps lets the first two be written only.
    const std::vector<std::string> overrides = {"runner.env_steps=300", "runner.checkpoint_every=100",
                                                "runner.eval_every=10", "runner.checkpoint_replay=true"};
    const fs::path reference = fresh_dir("fsize_reference");
    REQUIRE(run_ho2_train(reference, overrides).status == 0);
    const auto size_at = [&](std::int64_t step) { return fs::file_size(checkpoint_path(reference / "run", step)); };
    REQUIRE(size_at(300) > size_at(200));
    const fs::path dir = fresh_dir("fsize");
    const Outcome r = run_ho2_train(dir, overrides, (size_at(200) + size_at(300)) / 2);
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK(contains(r.err, "error: checkpoint at env step 300: cannot write " + checkpoint_path(dir / "run", 300).string() +
                              ": File too large"));
    CHECK(contains(r.err, "its newest checkpoint is " + checkpoint_path(dir / "run", 200).string()));
    CHECK(check_newest_checkpoint(dir / "run", config(overrides)).env_steps == 200);
    for (const auto& f : fs::directory_iterator(dir / "run" / "checkpoints"))
      CHECK_MESSAGE(f.path().extension() == ".ho2ckpt", f.path());  // no temporary file left
    CHECK_FALSE(fs::exists(checkpoint_path(dir / "run", 300)));
  }
}
