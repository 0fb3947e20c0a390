// The transport of distributed runs (docs/distributed.md), under mpirun with rank 0
// as the learner and every other rank as an actor rank, through the runtime's own
// mailbox (MPI_Isend; MPI_Improbe + MPI_Mrecv) and message layout:
//   mpirun -n 3 build/bin/bench_distributed [--label shm] [--seconds S] [--rate STEPS]
//   mpirun -n 3 --mca btl tcp,self build/bin/bench_distributed --label tcp
// Prints `key value` lines:
//   transport                      the --label given (what the launcher was told to use)
//   segment_steps, segment_bytes   one message: a 100-step hopper-sized trajectory piece
//   segments_per_s, mb_per_s       actor ranks sending flat out (at most 64 segments
//                                  ahead of rank 0's acknowledgements), rank 0
//                                  receiving and decoding every one
//   param_bytes                    the flat MPO policy's parameters, framed
//   param_pull_ms_mean/_p50/_p95   rank 1's request to the reply, 200 pulls
//   learner_steps_per_s_alone      flat MPO learner steps (Table 3 sizes, 1 thread)
//   learner_steps_per_s_receiving  the same while rank 0 takes in --rate env steps/s
//                                  (default 2000) from each actor rank into a replay
//   learner_overhead_ratio         receiving / alone (target >= 0.95), over three
//                                  alternating pairs of --seconds each
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ho2/ad/serialization.hpp"
#include "ho2/runtime/actor_messages.hpp"
#include "ho2/threads.hpp"
#include "../src/runtime/distributed/mpi/mailbox.hpp"
#include "learner_setup.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kSegmentSteps = 100;
constexpr std::int64_t kWindow = 64;   // segments a rank may send ahead of rank 0's acknowledgement
constexpr std::int64_t kAckEvery = 16;
constexpr int kPulls = 200;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

ho2::Episode segment(const ho2::EnvSpec& env) {
  ho2::Episode e;
  e.observation_size = env.observation_size;
  e.action_size = env.action_size;
  e.num_tasks = env.num_tasks();
  e.observations.assign(static_cast<std::size_t>((kSegmentSteps + 1) * env.observation_size), 0.25f);
  e.actions.assign(static_cast<std::size_t>(kSegmentSteps * env.action_size), -0.5f);
  e.rewards.assign(static_cast<std::size_t>(kSegmentSteps * env.num_tasks()), 1.f);
  e.options.assign(kSegmentSteps, 0);
  e.log_probs.assign(kSegmentSteps, -1.f);
  return e;
}

// Rank 0's side of a phase: takes messages until every actor rank said goodbye,
// decoding episodes (into `replay` when given), answering parameter requests with
// `params_frame` when given. Sends Stop after `seconds`. Returns what arrived before.
struct Intake {
  std::int64_t segments = 0;
  std::int64_t bytes = 0;
};
Intake serve(ho2::Mailbox& mail, int ranks, const ho2::EnvSpec& env, double seconds, ho2::ReplayBuffer* replay,
             const std::string* params_frame) {
  Intake in;
  const auto start = Clock::now();
  bool stopped = false;
  int goodbyes = 0;
  std::vector<std::int64_t> taken(static_cast<std::size_t>(ranks), 0);
  while (goodbyes < ranks - 1) {
    bool idle = true;
    while (auto m = mail.poll()) {
      idle = false;
      const ho2::Frame f = ho2::unframe(m->bytes, "actor rank " + std::to_string(m->source));
      if (f.kind == ho2::MessageKind::Episode) {
        const ho2::Episode e = ho2::decode_episode(f.payload, env, "bench");
        if (replay) replay->append(e);
        if (++taken[static_cast<std::size_t>(m->source)] % kAckEvery == 0)
          mail.send(m->source, ho2::frame(ho2::MessageKind::Grant, ho2::encode_counter(taken[static_cast<std::size_t>(m->source)])));
        if (!stopped) {
          ++in.segments;
          in.bytes += static_cast<std::int64_t>(m->bytes.size());
        }
      } else if (f.kind == ho2::MessageKind::ParamRequest && params_frame) {
        mail.send(m->source, *params_frame);
      } else if (f.kind == ho2::MessageKind::Goodbye) {
        ++goodbyes;
      }
    }
    if (!stopped && since(start) >= seconds) {
      for (int r = 1; r < ranks; ++r) mail.send(r, ho2::frame(ho2::MessageKind::Stop, {}));
      stopped = true;
    }
    mail.progress();
    if (idle) std::this_thread::sleep_for(std::chrono::microseconds(100));  // as the learner's hub
  }
  mail.flush(Clock::now() + std::chrono::seconds(10));
  return in;
}

// Takes rank 0's messages: true on Stop; `acknowledged` follows its acknowledgements.
bool stop_arrived(ho2::Mailbox& mail, std::int64_t& acknowledged) {
  while (auto m = mail.poll()) {
    const ho2::Frame f = ho2::unframe(m->bytes, "rank 0");
    if (f.kind == ho2::MessageKind::Stop) return true;
    if (f.kind == ho2::MessageKind::Grant) acknowledged = ho2::decode_counter(f.payload, "rank 0", "acknowledgement");
  }
  return false;
}

// An actor rank's side of a streaming phase: segments flat out (rate 0) or paced,
// never more than kWindow ahead of what rank 0 acknowledged (as credit bounds a run),
// so that the receiver's MPI never buffers an unbounded backlog.
void stream(ho2::Mailbox& mail, const std::string& framed, double steps_per_s) {
  const auto start = Clock::now();
  std::int64_t sent = 0, acknowledged = 0;
  while (!stop_arrived(mail, acknowledged)) {
    mail.progress();
    const bool due = steps_per_s <= 0 || static_cast<double>(sent * kSegmentSteps) < steps_per_s * since(start);
    if (due && sent - acknowledged < kWindow) {
      mail.send(0, framed);
      ++sent;
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  }
  mail.send(0, ho2::frame(ho2::MessageKind::Goodbye, {}));
  mail.flush(Clock::now() + std::chrono::seconds(10));
}

double learner_rate(BenchLearner& learner, double seconds) {
  const auto start = Clock::now();
  int steps = 0;
  while (steps < 5 || since(start) < seconds) {
    learner.optimizer->step(learner.batch);
    ++steps;
  }
  return steps / since(start);
}

// Rank 1's parameter pulls: the milliseconds from each request to its reply.
std::vector<double> pull_params(ho2::Mailbox& mail) {
  std::vector<double> ms;
  for (int i = 0; i < kPulls; ++i) {
    const auto start = Clock::now();
    mail.send(0, ho2::frame(ho2::MessageKind::ParamRequest, ho2::encode_counter(-1)));
    std::optional<ho2::Received> reply;
    while (!(reply = mail.poll())) mail.progress();
    ms.push_back(1e3 * since(start));
  }
  mail.send(0, ho2::frame(ho2::MessageKind::Goodbye, {}));
  mail.flush(Clock::now() + std::chrono::seconds(10));
  return ms;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  std::string label = "default";
  double seconds = 5, rate = 2000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--label") == 0) label = argv[i + 1];
    else if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[i + 1]);
    else if (std::strcmp(argv[i], "--rate") == 0) rate = std::atof(argv[i + 1]);
  }
  ho2::MpiSession session;
  const int rank = session.rank(), ranks = session.size();
  if (ranks < 2) {
    std::fprintf(stderr, "bench_distributed: run it under mpirun with 2 or more ranks\n");
    return 2;
  }
  ho2::set_num_threads(1);
  ho2::Mailbox mail;
  BenchLearner learner("mpo", 1);
  const std::string framed = ho2::frame(ho2::MessageKind::Episode, ho2::encode_episode(segment(learner.env)));

  // Phase 1: throughput, flat out.
  if (rank == 0) {
    const Intake in = serve(mail, ranks, learner.env, seconds, nullptr, nullptr);
    std::printf("transport %s\nactor_ranks %d\nsegment_steps %d\nsegment_bytes %zu\n", label.c_str(), ranks - 1,
                kSegmentSteps, framed.size());
    std::printf("segments_per_s %.1f\nmb_per_s %.2f\n", static_cast<double>(in.segments) / seconds,
                static_cast<double>(in.bytes) / seconds / 1e6);
  } else {
    stream(mail, framed, 0);
  }
  MPI_Barrier(MPI_COMM_WORLD);

  // Phase 2: parameter pulls of rank 1.
  double pull[3] = {0, 0, 0};
  if (rank == 0) {
    ho2::ParamsMessage p;
    std::ostringstream archive;
    ho2::save_parameters(learner.policy->parameters(), archive);
    p.parameters = archive.str();
    const std::string params_frame = ho2::frame(ho2::MessageKind::Params, ho2::encode_params(p));
    serve(mail, ranks, learner.env, 1e30, nullptr, &params_frame);  // until rank 1 is done
    std::printf("param_bytes %zu\n", params_frame.size());
    MPI_Recv(pull, 3, MPI_DOUBLE, 1, 99, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::printf("param_pull_ms_mean %.4f\nparam_pull_ms_p50 %.4f\nparam_pull_ms_p95 %.4f\n", pull[0], pull[1], pull[2]);
  } else if (rank == 1) {
    const std::vector<double> ms = pull_params(mail);
    double sum = 0;
    for (double v : ms) sum += v;
    pull[0] = sum / static_cast<double>(ms.size());
    pull[1] = percentile(ms, 0.5);
    pull[2] = percentile(ms, 0.95);
    MPI_Send(pull, 3, MPI_DOUBLE, 0, 99, MPI_COMM_WORLD);
  } else {
    mail.send(0, ho2::frame(ho2::MessageKind::Goodbye, {}));
    mail.flush(Clock::now() + std::chrono::seconds(10));
  }
  MPI_Barrier(MPI_COMM_WORLD);

  // Phase 3: the learner alone, then while taking in paced segments, three times in
  // turn (the machine's speed drifts between phases; pairs side by side cancel it).
  constexpr int kRounds = 3;
  if (rank == 0) {
    for (int i = 0; i < 2; ++i) learner.optimizer->step(learner.batch);  // warm-up
    ho2::ReplayBuffer replay(learner.env, 1000000);
    double alone = 0, receiving = 0;
    std::int64_t segments = 0;
    for (int round = 0; round < kRounds; ++round) {
      alone += learner_rate(learner, seconds);
      MPI_Barrier(MPI_COMM_WORLD);
      double rate_receiving = 0;
      std::thread learn([&] { rate_receiving = learner_rate(learner, seconds); });
      segments += serve(mail, ranks, learner.env, seconds, &replay, nullptr).segments;
      learn.join();
      receiving += rate_receiving;
      MPI_Barrier(MPI_COMM_WORLD);
    }
    std::printf("learner_steps_per_s_alone %.2f\nlearner_steps_per_s_receiving %.2f\n", alone / kRounds,
                receiving / kRounds);
    std::printf("receiving_segments_per_s %.1f\nlearner_overhead_ratio %.3f\n",
                static_cast<double>(segments) / (kRounds * seconds), receiving / alone);
  } else {
    for (int round = 0; round < kRounds; ++round) {
      MPI_Barrier(MPI_COMM_WORLD);
      stream(mail, framed, rate);
      MPI_Barrier(MPI_COMM_WORLD);
    }
  }
  std::fflush(stdout);
  return 0;
}
