#include "actor_rank.hpp"

#include <chrono>
#include <iostream>
#include <thread>

#include "../../byte_codec.hpp"
#include "../../run_threads.hpp"
#include "ho2/errors.hpp"
#include "ho2/runtime/trainer.hpp"

namespace ho2 {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kReportEvery = std::chrono::milliseconds(5);
// After a signal the rank stops stepping and waits this long for rank 0's stop.
constexpr auto kStopWait = std::chrono::seconds(60);

}  // namespace

ActorRank::ActorRank(const ExperimentConfig& config, const MpiSession& session, std::int64_t start_env_steps)
    : experiment_(config), session_(session), policy_refresh_(config.runner.get_int("policy_refresh")),
      params_(experiment_.make_policy()),
      actors_(experiment_, static_cast<int>(config.runner.get_int("actors")),
              (session.rank() - 1) * static_cast<int>(config.runner.get_int("actors")), *this, " of its rank") {
  if (session.rank() == 1 && config.runner.get_string("evaluate_on") == "actor_rank")
    evaluator_ = std::make_unique<Evaluator>(experiment_, static_cast<int>(config.runner.get_int("eval_episodes")),
                                             config.runner.get_string("eval_action") == "mean");
  if (start_env_steps > 0) actors_.start_streams_at(start_env_steps);
}

std::string ActorRank::name() const { return "actor rank " + std::to_string(session_.rank()) + " (" + session_.host() + ")"; }

void ActorRank::deliver(const Episode& episode) {
  std::string payload = encode_episode(episode);
  std::lock_guard lock(outbox_mutex_);
  ++sent_.episodes;
  sent_.transitions += episode.length();
  sent_.episode_checksum += episode_checksum(payload);
  outbox_.push_back(frame(MessageKind::Episode, payload));
}

// One env step of the rank's credit, once parameters have arrived.
ActorHost::Claim ActorRank::claim() {
  if (params_.version() < 0) return {Claim::Wait};
  std::int64_t claimed = claimed_.load();
  while (claimed < granted_.load())
    if (claimed_.compare_exchange_weak(claimed, claimed + 1)) return {Claim::Step, claimed + 1};
  return {Claim::Wait};
}

void ActorRank::stepped(std::size_t actor, std::int64_t version) {
  const ActorStats stats = actors_.actor(actor).take_stats();  // only this thread steps it
  std::lock_guard lock(outbox_mutex_);
  ++report_.steps;
  report_.version_sum += static_cast<double>(version);
  report_.stats += stats;
}

// The step's exception names the actor and the step (ActorPool).
void ActorRank::actor_failed() {
  try {
    throw;
  } catch (const std::exception& e) {
    record_failure(e.what());
  } catch (...) {
    record_failure("an exception of unknown type");
  }
}

void ActorRank::record_failure(const std::string& what) {
  std::lock_guard lock(outbox_mutex_);
  if (failure_.empty()) failure_ = name() + ", " + what;
  threads_done_ = true;
}

void ActorRank::load_params(const ParamsMessage& p) {
  if (p.parameters.empty()) return;  // the version held is the newest
  params_.load(p);
}

void ActorRank::handle(const Frame& f) {
  const std::string from = "rank 0";
  switch (f.kind) {
    case MessageKind::Grant:
      granted_ = std::max(granted_.load(), decode_counter(f.payload, from, "credit"));
      return;
    case MessageKind::Params:
      load_params(decode_params(f.payload, experiment_.env().observation_size, from));
      return;
    case MessageKind::EvalRequest:
      if (!evaluator_) throw MessageError("message from rank 0: an evaluation request to a rank that does not evaluate");
      evaluation_due_ = decode_counter(f.payload, from, "evaluation request");
      return;
    default:
      throw MessageError("message from rank 0: kind " + std::to_string(static_cast<int>(f.kind)) +
                         " is not one an actor rank reads");
  }
}

// Evaluates the parameters held when a request is taken up (rank 0 sends its newest
// before each request); a request that arrives during an evaluation waits for it,
// and only the newest of several waits.
void ActorRank::evaluation_loop() {
  while (!threads_done_.load()) {
    const std::int64_t due = evaluation_due_.exchange(-1);
    if (due < 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    params_.copy_to(*evaluator_);
    EvalResult result;
    try {
      result = evaluator_->run(due);
    } catch (const std::exception& e) {
      record_failure("the evaluation at env step " + std::to_string(due) + ": " + e.what());
      return;
    }
    std::lock_guard lock(outbox_mutex_);
    ++sent_.evaluations;
    outbox_.push_back(frame(MessageKind::EvalResult, encode_eval_result(result)));
  }
}

void ActorRank::send_outbox() {
  std::deque<std::string> out;
  {
    std::lock_guard lock(outbox_mutex_);
    out.swap(outbox_);
  }
  for (std::string& bytes : out) mailbox_.send(0, std::move(bytes));
}

void ActorRank::send_report() {
  ActorReport r;
  {
    std::lock_guard lock(outbox_mutex_);
    if (report_.steps == 0) return;
    r = report_;
    report_ = ActorReport{};
  }
  mailbox_.send(0, frame(MessageKind::Report, encode_report(r)));
}

int ActorRank::run() {
  bool failure_sent = false, stop = false, request_out = true;
  std::int64_t claimed_at_request = 0;
  Clock::time_point last_report = Clock::now(), signalled{};
  mailbox_.send(0, frame(MessageKind::ParamRequest, encode_counter(-1)));
  {
    ThreadGroup threads(threads_done_);
    for (std::size_t i = 0; i < actors_.size(); ++i)
      threads.spawn([this, i] {
        try {
          actors_.run_thread(i, *this, params_, policy_refresh_);
        } catch (...) {
          actor_failed();
        }
      });
    if (evaluator_) threads.spawn([this] { evaluation_loop(); });
    while (!stop) {
      try {
        while (auto message = mailbox_.poll()) {
          const Frame f = unframe(message->bytes, "rank 0");
          if (f.kind == MessageKind::Stop) {
            stop = true;
            break;
          }
          if (f.kind == MessageKind::Params) request_out = false;
          handle(f);
        }
      } catch (const std::exception& e) {
        record_failure(std::string("its transport: ") + e.what());
      }
      if (!request_out && claimed_.load() - claimed_at_request >= policy_refresh_) {
        mailbox_.send(0, frame(MessageKind::ParamRequest, encode_counter(params_.version())));
        request_out = true;
        claimed_at_request = claimed_.load();
      }
      send_outbox();
      if (Clock::now() - last_report >= kReportEvery || claimed_.load() >= granted_.load()) {
        send_report();
        last_report = Clock::now();
      }
      {
        std::lock_guard lock(outbox_mutex_);
        if (!failure_.empty() && !failure_sent) {
          mailbox_.send(0, frame(MessageKind::Failure, failure_));
          failure_sent = true;
        }
      }
      if (stop_requested() && signalled == Clock::time_point{}) {
        threads_done_ = true;  // a signal: no more steps; rank 0 (signalled too) says when to go
        signalled = Clock::now();
      }
      if (signalled != Clock::time_point{} && Clock::now() - signalled > kStopWait) break;
      mailbox_.progress();
      std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
  }  // the actor threads stop and join: an episode they finished is in the outbox
  send_outbox();
  send_report();
  Goodbye goodbye;
  {
    std::lock_guard lock(outbox_mutex_);
    goodbye = sent_;
  }
  goodbye.params_version = params_.version();
  if (goodbye.params_version >= 0) goodbye.params_checksum = params_.checksum();
  mailbox_.send(0, frame(MessageKind::Goodbye, encode_goodbye(goodbye)));
  if (!mailbox_.flush(Clock::now() + std::chrono::seconds(30)))
    std::cerr << name() << ": messages to rank 0 still pending at exit\n";
  if (!stop) std::cerr << name() << ": no stop from rank 0 within " << kStopWait.count() << " s of the signal\n";
  return failure_.empty() ? 0 : 1;
}

}  // namespace ho2
