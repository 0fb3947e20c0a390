#include "learner_hub.hpp"

#include <iostream>
#include <numeric>

#include "../../byte_codec.hpp"
#include "ho2/errors.hpp"
#include "ho2/runtime/trainer.hpp"

namespace ho2 {
namespace {

using Clock = std::chrono::steady_clock;
// How long the ranks have to say goodbye once told to stop (their steps in flight
// finish first: a simulator step, an episode's last message). After a signal, less:
// the launcher signals every rank, and a dead rank (whose death is what made mpirun
// signal) never answers, while mpirun's own grace before SIGKILL runs.
constexpr auto kGoodbyeDeadline = std::chrono::seconds(60);
constexpr auto kGoodbyeDeadlineSignalled = std::chrono::seconds(5);

}  // namespace

LearnerHub::LearnerHub(const MpiSession& session, std::int64_t credit)
    : session_(session), credit_(credit), ranks_(static_cast<std::size_t>(session.size())) {}

LearnerHub::~LearnerHub() { stop(); }

void LearnerHub::start(LearnerEndpoint& learner) {
  learner_ = &learner;
  thread_ = std::thread([this] { serve(); });
}

// Without start() (the learner failed to build), the ranks are still stopped here,
// so that none is left waiting and MPI_Finalize meets them all.
void LearnerHub::stop() {
  if (stopped_) return;
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
  else serve();
  stopped_ = true;
}

void LearnerHub::serve() {
  Clock::time_point deadline{};
  while (true) {
    bool busy = false;
    try {
      while (auto message = mailbox_.poll()) {
        handle(*message);
        busy = true;
      }
      if (!stopping_) {
        grant_credit();
        send_evaluation_request();
      }
      else if (!stop_sent_) {
        for (int r = 1; r < session_.size(); ++r) mailbox_.send(r, frame(MessageKind::Stop, {}));
        stop_sent_ = true;
        deadline = Clock::now() + (stop_requested() ? kGoodbyeDeadlineSignalled : kGoodbyeDeadline);
      }
      mailbox_.progress();
    } catch (const std::exception& e) {
      fail(std::string("the distributed transport on rank 0 (") + session_.host() + "): " + e.what());
    }
    if (stop_sent_ && (all_said_goodbye() || Clock::now() >= deadline)) break;
    if (!busy) std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  for (int r = 1; r < session_.size(); ++r)
    if (!ranks_[static_cast<std::size_t>(r)].said_goodbye)
      std::cerr << "\ndistributed: " << name(r) << " did not say goodbye in time\n";
  mailbox_.flush(Clock::now() + std::chrono::seconds(10));
}

void LearnerHub::handle(const Received& m) {
  const std::string from = name(m.source);
  const Frame f = unframe(m.bytes, from);
  RankState& rank = ranks_[static_cast<std::size_t>(m.source)];
  {
    std::lock_guard lock(rows_mutex_);
    rank.row.bytes += static_cast<std::int64_t>(m.bytes.size());
  }
  switch (f.kind) {
    case MessageKind::Episode: {
      ++rank.episodes;
      rank.checksum += episode_checksum(f.payload);
      if (!learner_) return;
      const Episode episode = decode_episode(f.payload, learner_->env(), from);
      rank.transitions += episode.length();
      learner_->deliver(episode, m.bytes.size());
      return;
    }
    case MessageKind::Report: {
      const ActorReport report = decode_report(f.payload, from);
      rank.used += report.steps;
      if (!learner_) return;
      const double staleness =
          static_cast<double>(report.steps) * static_cast<double>(learner_->published_version()) - report.version_sum;
      rank.staleness_sum += staleness;
      {
        std::lock_guard lock(rows_mutex_);
        rank.row.env_steps += report.steps;
        rank.row.staleness_sum += staleness;
      }
      learner_->report(report, m.bytes.size());
      return;
    }
    case MessageKind::ParamRequest:
      // After Stop a rank reads no more: parameters sent then would not be the ones it holds.
      if (learner_ && !stop_sent_) answer_params_request(m.source, decode_counter(f.payload, from, "parameter request"));
      return;
    case MessageKind::EvalResult: {
      ++rank.evaluations;
      if (!learner_) return;
      learner_->evaluated(decode_eval_result(f.payload, learner_->env().num_tasks(), from));
      return;
    }
    case MessageKind::Goodbye:
      check_goodbye(m.source, decode_goodbye(f.payload, from));
      return;
    case MessageKind::Failure:
      fail(std::string(f.payload));
      return;
    case MessageKind::Params: case MessageKind::Grant: case MessageKind::Stop: case MessageKind::EvalRequest:
      break;
  }
  throw MessageError("message from " + from + ": a kind only the learner sends (" +
                     std::to_string(static_cast<int>(f.kind)) + ")");
}

// The newest parameters, or an empty answer when the rank holds them already.
void LearnerHub::answer_params_request(int r, std::int64_t have) {
  if (have >= learner_->published_version()) {
    mailbox_.send(r, frame(MessageKind::Params, encode_params({have, {}, {}})));
    return;
  }
  send_newest_params(r);
}

// Each version is serialised and framed once, however many ranks ask.
void LearnerHub::send_newest_params(int r) {
  if (params_frame_version_ != learner_->published_version()) {
    const ParamsMessage p = learner_->published_params();
    params_frame_ = frame(MessageKind::Params, encode_params(p));
    params_frame_version_ = p.version;
    params_frame_checksum_ = fnv1a(p.parameters);
  }
  RankState& rank = ranks_[static_cast<std::size_t>(r)];
  rank.params_version = params_frame_version_;
  rank.params_checksum = params_frame_checksum_;
  mailbox_.send(r, params_frame_);
}

// The evaluating rank gets the newest parameters first (unless it holds them), so it
// evaluates the policy as published when the evaluation came due.
void LearnerHub::send_evaluation_request() {
  const std::int64_t due = evaluation_due_.exchange(-1);
  if (due < 0 || !learner_) return;
  if (ranks_[static_cast<std::size_t>(kEvaluatingRank)].params_version < learner_->published_version()) send_newest_params(kEvaluatingRank);
  mailbox_.send(kEvaluatingRank, frame(MessageKind::EvalRequest, encode_counter(due)));
}

// What the rank says it sent and holds against what arrived and was sent to it: a
// lost, repeated or altered episode, or parameters that changed on the way, end
// the run.
void LearnerHub::check_goodbye(int r, const Goodbye& g) {
  RankState& rank = ranks_[static_cast<std::size_t>(r)];
  rank.said_goodbye = true;
  if (!learner_) return;
  if (g.episodes != rank.episodes || g.transitions != rank.transitions || g.episode_checksum != rank.checksum) {
    fail(name(r) + " sent " + std::to_string(g.episodes) + " episodes (" + std::to_string(g.transitions) +
         " transitions), the learner received " + std::to_string(rank.episodes) + " (" +
         std::to_string(rank.transitions) + ")" + (g.episodes == rank.episodes ? " with another checksum" : ""));
    return;
  }
  if (g.params_version != rank.params_version || g.params_checksum != rank.params_checksum) {
    fail(name(r) + " holds the parameters of learner step " + std::to_string(g.params_version) +
         " (checksum " + std::to_string(g.params_checksum) + "), the learner sent it step " +
         std::to_string(rank.params_version) + " (checksum " + std::to_string(rank.params_checksum) + ")");
    return;
  }
  if (g.evaluations != rank.evaluations) {
    fail(name(r) + " sent " + std::to_string(g.evaluations) + " evaluations, the learner received " +
         std::to_string(rank.evaluations));
    return;
  }
  const double staleness = rank.used > 0 ? rank.staleness_sum / static_cast<double>(rank.used) : 0.0;
  std::cerr << "\ndistributed: " << name(r) << ": " << rank.used << " env steps, mean policy staleness " << staleness
            << " learner steps; " << rank.episodes << " episodes, " << rank.transitions
            << " transitions received, checksums match; it acts with the parameters of learner step "
            << rank.params_version << ", as sent";
  if (rank.evaluations > 0) std::cerr << "; it ran " << rank.evaluations << " evaluations";
  std::cerr << "\n";
}

// Credit in steps of `credit_` to every rank that has used half of what it holds,
// while the total stays within what the learner allows. The first rank asked turns
// round, so that when the learner's ratio is what limits, every rank gets its share.
void LearnerHub::grant_credit() {
  if (!learner_) return;
  const std::int64_t allowed = learner_->steps_allowed();
  std::int64_t granted = 0;
  for (const RankState& rank : ranks_) granted += rank.granted;
  const int actor_ranks = session_.size() - 1;
  next_rank_ = next_rank_ % actor_ranks + 1;
  for (int k = 0; k < actor_ranks && granted < allowed; ++k) {
    const int r = (next_rank_ - 1 + k) % actor_ranks + 1;
    RankState& rank = ranks_[static_cast<std::size_t>(r)];
    if (rank.granted - rank.used > credit_ / 2) continue;
    const std::int64_t more = std::min(credit_, allowed - granted);
    rank.granted += more;
    granted += more;
    mailbox_.send(r, frame(MessageKind::Grant, encode_counter(rank.granted)));
  }
}

std::vector<RankRow> LearnerHub::take_rows() {
  std::lock_guard lock(rows_mutex_);
  std::vector<RankRow> rows;
  for (int r = 1; r < session_.size(); ++r) {
    RankRow& row = ranks_[static_cast<std::size_t>(r)].row;
    row.rank = r;
    rows.push_back(row);
    row = RankRow{};
  }
  return rows;
}

bool LearnerHub::all_said_goodbye() const {
  for (int r = 1; r < session_.size(); ++r)
    if (!ranks_[static_cast<std::size_t>(r)].said_goodbye) return false;
  return true;
}

void LearnerHub::fail(const std::string& message) {
  if (learner_) learner_->fail(message);
  else std::cerr << "\ndistributed: " << message << "\n";
}

}  // namespace ho2
