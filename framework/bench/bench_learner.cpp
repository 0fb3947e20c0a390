// Learner throughput of MPO, RHPO and HO2: one MpoOptimizer step on replayed
// segments at the HO2 paper's gym sizes (Table 3: batch 256, sequence length 8, 20
// action samples, 256-256 policy and critic, 4 options; hopper: observation 11,
// action 3), and on single transitions (T = 1, the flat MPO setting), at 1 and 2
// kernel threads. Prints `key value` lines:
//   <algo>_<shape>_steps_per_s_t<threads>, <algo>_<shape>_gflops_t<threads>
// with algo in {mpo, rhpo, ho2} and shape in {seq8, flat}, and
//   <algo>_<shape>_cpu_ms_per_step_t<threads>
// the process CPU time per step (all threads together), which stays meaningful on
// a machine shared with other jobs, where wall-clock rates drop. GFLOP/s counts the dense
// products of the step (2 flops per weight and row forward, twice that backward):
// target policy over T+1 steps, online policy forward + backward, target critic on
// the N samples of every state (the observation part of its first layer once per
// state), critic forward + backward.
//
// An optional argument runs only the configurations whose "<algo>_<shape>_t<threads>"
// contains it (e.g. `bench_learner mpo_flat`).
//
// The policy, inference and optimizer sources are compiled in (policies/gaussian,
// mixture, options; plugins/forward; optimizers/mpo), so the numbers measure the
// code without plugin-loading overhead.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ho2/plugin_loader.hpp"
#include "ho2/threads.hpp"
#include "learner_setup.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double weight_count(ho2::ParameterSet& params) {
  double n = 0;
  for (const ho2::Parameter& p : params) n += static_cast<double>(p.value.size());
  return n;
}

// Critic weights at the default sizes: [obs + A + K] -> 256 -> 256 -> 1.
double critic_weights(int K) { return (kObservation + kAction + K) * 256.0 + 256.0 * 256.0 + 256.0; }

struct Result {
  double steps_per_s = 0;
  double gflops = 0;
  double cpu_ms_per_step = 0;
};

Result measure(const std::string& algo, int T, int threads) {
  ho2::set_num_threads(threads);
  BenchLearner learner(algo, T);
  ho2::PolicyHead* policy = learner.policy.get();
  ho2::MpoOptimizer& optimizer = *learner.optimizer;
  const ho2::SegmentBatch& batch = learner.batch;
  const int K = policy->num_options();

  for (int i = 0; i < 2; ++i) optimizer.step(batch);  // warm-up: tapes and buffers reach their size
  // At least 5 steps and 3 seconds: a fraction of a second of steps is at the mercy
  // of one scheduler hiccup.
  int steps = 0;
  double seconds = 0;
  const auto start = Clock::now();
  const double cpu_start = process_cpu_seconds();
  while (steps < 5 || seconds < 3.0) {
    optimizer.step(batch);
    ++steps;
    seconds = std::chrono::duration<double>(Clock::now() - start).count();
  }
  const double cpu_seconds = process_cpu_seconds() - cpu_start;

  const double R = static_cast<double>(T) * kBatch, R1 = R + kBatch;
  const double pw = weight_count(policy->parameters()), qw = critic_weights(K);
  // The target critic's first-layer observation weights multiply each state once
  // (its share, BasicMlp::leading), the rest once per sample.
  const double shared = kObservation * 256.0;
  const double flops = 2 * R1 * pw + 6 * R * pw + 2 * R1 * shared + 2 * kSamples * R1 * (qw - shared) + 6 * R * qw;
  Result r;
  r.steps_per_s = steps / seconds;
  r.gflops = flops * r.steps_per_s * 1e-9;
  r.cpu_ms_per_step = 1e3 * cpu_seconds / steps;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string filter = argc > 1 ? argv[1] : "";
  for (const char* algo : {"mpo", "rhpo", "ho2"}) {
    for (int T : {8, 1}) {
      const std::string shape = T == 8 ? "seq8" : "flat";
      for (int threads : {1, 2}) {
        const std::string name = std::string(algo) + "_" + shape + "_t" + std::to_string(threads);
        if (name.find(filter) == std::string::npos) continue;
        const Result r = measure(algo, T, threads);
        std::printf("%s_%s_steps_per_s_t%d %.3f\n", algo, shape.c_str(), threads, r.steps_per_s);
        std::printf("%s_%s_gflops_t%d %.3f\n", algo, shape.c_str(), threads, r.gflops);
        std::printf("%s_%s_cpu_ms_per_step_t%d %.3f\n", algo, shape.c_str(), threads, r.cpu_ms_per_step);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
