#include "actor_rank.hpp"

#include <chrono>
#include <iostream>
#include <sstream>
#include <thread>

#include "../../byte_codec.hpp"
#include "../../run_threads.hpp"
#include "ho2/ad/serialization.hpp"
#include "ho2/errors.hpp"
#include "ho2/runtime/trainer.hpp"

namespace ho2 {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kReportEvery = std::chrono::milliseconds(5);
// After a signal the rank stops stepping and waits this long for rank 0's stop.
constexpr auto kStopWait = std::chrono::seconds(60);

std::string serialized(const ParameterSet& p) {
  std::ostringstream out;
  save_parameters(p, out);
  return out.str();
}

}  // namespace

ActorRank::ActorRank(const ExperimentConfig& config, const MpiSession& session, std::int64_t start_env_steps)
    : experiment_(config), session_(session), policy_refresh_(config.runner.get_int("policy_refresh")),
      params_(experiment_.make_policy()) {
  const int per_rank = static_cast<int>(config.runner.get_int("actors"));
  for (int i = 0; i < per_rank; ++i) {
    const int index = (session.rank() - 1) * per_rank + i;
    auto actor = std::make_unique<Actor>(experiment_, index, static_cast<EpisodeSink&>(*this));
    if (start_env_steps > 0)
      actor->restore(Rng(experiment_.seed()).split(1000 + static_cast<std::uint64_t>(index)).split(
                         static_cast<std::uint64_t>(start_env_steps)).state(),
                     0);
    actors_.push_back(std::move(actor));
  }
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

// One env step of the rank's credit, if any is left.
bool ActorRank::claim_step() {
  std::int64_t claimed = claimed_.load();
  while (claimed < granted_.load())
    if (claimed_.compare_exchange_weak(claimed, claimed + 1)) return true;
  return false;
}

void ActorRank::actor_loop(std::size_t i) {
  Actor& actor = *actors_[i];
  std::int64_t since_refresh = 0, acting_version = -1;
  while (!threads_done_.load()) {
    if (version_.load() < 0 || !claim_step()) {
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      continue;
    }
    if (acting_version < 0 || ++since_refresh >= policy_refresh_) {
      std::lock_guard lock(params_mutex_);
      actor.policy().copy_parameters(params_->parameters(), scaling_);
      acting_version = version_.load();
      since_refresh = 0;
    }
    try {
      actor.step();
    } catch (const std::exception& e) {
      record_failure("actor " + std::to_string(i) + " at env step " + std::to_string(claimed_.load()) + " of its rank: " +
                     e.what());
      return;
    }
    const ActorStats stats = actor.take_stats();
    std::lock_guard lock(outbox_mutex_);
    ++report_.steps;
    report_.version_sum += static_cast<double>(acting_version);
    report_.stats += stats;
  }
}

void ActorRank::record_failure(const std::string& what) {
  std::lock_guard lock(outbox_mutex_);
  if (failure_.empty()) failure_ = name() + ", " + what;
  threads_done_ = true;
}

void ActorRank::load_params(const ParamsMessage& p) {
  if (p.parameters.empty()) return;  // the version held is the newest
  std::lock_guard lock(params_mutex_);
  std::istringstream in(p.parameters);
  load_parameters(params_->parameters(), in);
  scaling_ = p.scaling;
  version_ = p.version;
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
    default:
      throw MessageError("message from rank 0: kind " + std::to_string(static_cast<int>(f.kind)) +
                         " is not one an actor rank reads");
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
    for (std::size_t i = 0; i < actors_.size(); ++i) threads.spawn([this, i] { actor_loop(i); });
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
        mailbox_.send(0, frame(MessageKind::ParamRequest, encode_counter(version_.load())));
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
  {
    std::lock_guard lock(params_mutex_);
    goodbye.params_version = version_.load();
    if (goodbye.params_version >= 0) goodbye.params_checksum = fnv1a(serialized(params_->parameters()));
  }
  mailbox_.send(0, frame(MessageKind::Goodbye, encode_goodbye(goodbye)));
  if (!mailbox_.flush(Clock::now() + std::chrono::seconds(30)))
    std::cerr << name() << ": messages to rank 0 still pending at exit\n";
  if (!stop) std::cerr << name() << ": no stop from rank 0 within " << kStopWait.count() << " s of the signal\n";
  return failure_.empty() ? 0 : 1;
}

}  // namespace ho2
