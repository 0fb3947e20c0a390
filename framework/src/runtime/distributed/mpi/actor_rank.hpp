#pragma once
// An actor rank of a distributed run (docs/distributed.md): runner.actors actor
// threads with their own simulators, acting with the newest parameters the learner
// sent, taking env steps only against the credit it granted; the main thread moves
// the messages. Its actors' seeds derive from their index over all ranks, and on a
// resumed run also from the env step it resumes at, so no episode seed repeats.
// With runner.evaluate_on = "actor_rank", rank 1 also runs the evaluations rank 0
// asks for, in a thread beside its actors.
#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ho2/experiment_config.hpp"
#include "ho2/runtime/actor.hpp"
#include "ho2/runtime/actor_messages.hpp"
#include "ho2/runtime/evaluator.hpp"
#include "ho2/runtime/experiment.hpp"
#include "../../actor_pool.hpp"
#include "../../policy_store.hpp"
#include "mailbox.hpp"

namespace ho2 {

class ActorRank final : private EpisodeSink, private ActorHost {
 public:
  ActorRank(const ExperimentConfig& config, const MpiSession& session, std::int64_t start_env_steps);
  // Runs until rank 0 says stop; 0, or 1 when its actors failed.
  int run();

 private:
  // From the actor threads: their episodes, their steps against the credit.
  void deliver(const Episode& episode) override;
  Claim claim() override;
  void stepped(std::size_t actor, std::int64_t version) override;
  void actor_failed() override;
  bool stopping() const override { return threads_done_.load(); }
  void handle(const Frame& message);  // a grant, parameters or an evaluation request
  void evaluation_loop();
  void load_params(const ParamsMessage& params);
  void send_outbox();
  void send_report();
  void record_failure(const std::string& what);
  std::string name() const;

  Experiment experiment_;
  const MpiSession& session_;
  Mailbox mailbox_;
  std::int64_t policy_refresh_;
  PolicyStore params_;  // the learner's newest parameters as received
  ActorPool actors_;
  // runner.evaluate_on = "actor_rank", on rank 1: evaluations in a thread of their own.
  std::unique_ptr<Evaluator> evaluator_;
  std::atomic<std::int64_t> evaluation_due_{-1};  // the env step of a request not started yet

  std::atomic<std::int64_t> granted_{0}, claimed_{0};
  std::atomic<bool> threads_done_{false};

  std::mutex outbox_mutex_;  // episodes to send, what was sent, the report being gathered
  std::deque<std::string> outbox_;
  Goodbye sent_;
  ActorReport report_;
  std::string failure_;  // the first failure of an actor thread
};

}  // namespace ho2
