#pragma once
// Rank 0's transport (docs/distributed.md): one thread that takes the actor ranks'
// messages into the learner, hands out credit (env steps each rank may take) so the
// learner_steps_per_env_step ratio holds over all ranks, answers parameter requests,
// and at the end stops the ranks and checks what each says it sent against what
// arrived.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "../../remote_actors.hpp"
#include "mailbox.hpp"

namespace ho2 {

class LearnerHub final : public RemoteActors {
 public:
  // `credit` env steps at a time per rank.
  LearnerHub(const MpiSession& session, std::int64_t credit);
  ~LearnerHub() override;
  LearnerHub(const LearnerHub&) = delete;
  LearnerHub& operator=(const LearnerHub&) = delete;

  int ranks() const override { return session_.size() - 1; }
  std::vector<RankRow> take_rows() override;
  void request_evaluation(std::int64_t env_steps) override { evaluation_due_ = env_steps; }
  void start(LearnerEndpoint& learner) override;
  void stop() override;

 private:
  // What one actor rank was granted and used, and what arrived from it.
  struct RankState {
    std::int64_t granted = 0, used = 0;
    double staleness_sum = 0;  // over its env steps: learner steps behind the version acted with
    RankRow row;               // since the last metrics row (under rows_mutex_)
    std::int64_t episodes = 0, transitions = 0;
    std::uint64_t checksum = 0;
    std::int64_t params_version = -1;  // the last parameters sent to it
    std::uint64_t params_checksum = 0;
    std::int64_t evaluations = 0;
    bool said_goodbye = false;
  };
  // The rank that evaluates when runner.evaluate_on = "actor_rank".
  static constexpr int kEvaluatingRank = 1;
  void serve();
  void handle(const Received& message);
  void answer_params_request(int rank, std::int64_t have);
  void send_newest_params(int rank);
  void send_evaluation_request();
  void check_goodbye(int rank, const Goodbye& goodbye);
  void grant_credit();
  bool all_said_goodbye() const;
  void fail(const std::string& message);
  std::string name(int rank) const { return "actor rank " + std::to_string(rank); }

  const MpiSession& session_;
  const std::int64_t credit_;
  Mailbox mailbox_;
  LearnerEndpoint* learner_ = nullptr;  // null before start(): messages are taken, not used
  std::vector<RankState> ranks_;        // by rank; [0] unused
  std::string params_frame_;            // the newest parameters, framed once per version
  std::int64_t params_frame_version_ = -1;
  std::uint64_t params_frame_checksum_ = 0;
  std::mutex rows_mutex_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::int64_t> evaluation_due_{-1};  // the env step of a request not sent yet
  bool stop_sent_ = false;
  int next_rank_ = 0;  // the actor rank grant_credit() asks first next time
  bool stopped_ = false;
  std::thread thread_;
};

}  // namespace ho2
