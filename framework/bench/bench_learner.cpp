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
// Pixel shapes (HO2 only: the three algorithms share the conv torsos), T = 8:
//   ho2_pixels_goto32_*: the small pixel task (configs/goto_ball_pixels.toml): one
//     32x32 camera, 28 floats, 2 actions, conv [16, 32, 32], 128-128 networks,
//     batch 64, one task;
//   ho2_pixels_bic64_*: the HO2 paper's ball_in_cup from pixels (B.2): two 64x64 RGB
//     cameras, 28 floats, 4 actions, conv torsos [128, 64, 64] (kernels 4, 3, 3,
//     stride 2) in policy and critic, one task, batch 32;
//   ho2_pixels_bic64_b256_*: the same at the paper's batch 256;
// with steps_per_s, cpu_ms_per_step and peak_rss_mb (the process's peak resident
// memory so far, to size machines by) only: the conv products are not counted in a
// GFLOP/s figure.
//
// An optional argument runs only the configurations whose "<algo>_<shape>_t<threads>"
// contains it (e.g. `bench_learner mpo_flat`, `bench_learner pixels`).
//
// The policy, inference and optimizer sources are compiled in (policies/gaussian,
// mixture, options; plugins/forward; optimizers/mpo), so the numbers measure the
// code without plugin-loading overhead.
#include <sys/resource.h>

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

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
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

struct Timing {
  int steps = 0;
  double seconds = 0, cpu_seconds = 0;
};

// Steps after `warm_up` untimed ones (tapes and buffers reach their size): at least
// `min_steps` and 3 seconds, since a fraction of a second of steps is at the mercy of
// one scheduler hiccup.
Timing time_steps(BenchLearner& learner, int warm_up, int min_steps) {
  for (int i = 0; i < warm_up; ++i) learner.optimizer->step(learner.batch);
  Timing t;
  const auto start = Clock::now();
  const double cpu_start = process_cpu_seconds();
  while (t.steps < min_steps || t.seconds < 3.0) {
    learner.optimizer->step(learner.batch);
    ++t.steps;
    t.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  }
  t.cpu_seconds = process_cpu_seconds() - cpu_start;
  return t;
}

Result measure(const std::string& algo, int T, int threads) {
  ho2::set_num_threads(threads);
  BenchLearner learner(algo, T);
  ho2::PolicyHead* policy = learner.policy.get();
  const int K = policy->num_options();
  const Timing timing = time_steps(learner, 2, 5);
  const int steps = timing.steps;
  const double seconds = timing.seconds, cpu_seconds = timing.cpu_seconds;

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

struct PixelShape {
  const char* name;
  int proprio, action, cameras, size, batch;
  std::vector<std::string> policy, optimizer;
};

const std::vector<PixelShape>& pixel_shapes() {
  static const std::vector<PixelShape> shapes = {
      // The small shape first: the peak resident memory only grows.
      {"pixels_goto32", 28, 2, 1, 32, 64, {"conv_channels=[16, 32, 32]", "torso=[128, 128]"},
       {"critic_conv_channels=[16, 32, 32]", "critic_torso=[128, 128]"}},
      {"pixels_bic64", 28, 4, 2, 64, 32, {}, {}},
      {"pixels_bic64_b256", 28, 4, 2, 64, 256, {}, {}},
  };
  return shapes;
}

Result measure_pixels(const PixelShape& shape, int threads) {
  ho2::set_num_threads(threads);
  BenchLearner learner("ho2", 8, pixel_env(shape.proprio, shape.action, shape.cameras, shape.size), shape.policy,
                       shape.optimizer, shape.batch);
  const Timing timing = time_steps(learner, 1, 2);
  return {timing.steps / timing.seconds, 0, 1e3 * timing.cpu_seconds / timing.steps};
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
  for (const PixelShape& shape : pixel_shapes()) {
    for (int threads : {1, 2}) {
      const std::string name = std::string("ho2_") + shape.name + "_t" + std::to_string(threads);
      if (name.find(filter) == std::string::npos) continue;
      const Result r = measure_pixels(shape, threads);
      std::printf("ho2_%s_steps_per_s_t%d %.4f\n", shape.name, threads, r.steps_per_s);
      std::printf("ho2_%s_cpu_ms_per_step_t%d %.1f\n", shape.name, threads, r.cpu_ms_per_step);
      std::printf("ho2_%s_peak_rss_mb_t%d %.0f\n", shape.name, threads, peak_rss_mb());
      std::fflush(stdout);
    }
  }
  return 0;
}
