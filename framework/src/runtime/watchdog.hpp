#pragma once
// The watchdog of a run (runner.step_timeout_s): every place that calls into a
// plugin (an actor's step, the learner's optimizer step, the evaluator's steps) marks
// the call it is in; a thread of the watchdog's own checks the marks, and when one
// call has run longer than the timeout it hands a report naming the place, the step
// and the plugins to `on_hang`. A hung call can be neither cancelled nor joined, so
// the trainer's `on_hang` ends the process.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace ho2 {

// One place whose calls are watched, as the report names it:
// "<who> at <step_name> <step>: <call> has not returned within ...".
struct WatchedPlace {
  std::string who;        // "actor 0", "the learner", "the evaluation"
  std::string step_name;  // "env step", "learner step"
  std::string call;       // "its step (simulator plugin 'x', policy plugin 'y')"
};

class Watchdog {
 public:
  // No thread (and no report ever) when timeout_s <= 0.
  Watchdog(double timeout_s, std::vector<WatchedPlace> places, std::function<void(const std::string&)> on_hang);
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  // Marks one call at `place` from its construction to its destruction; restart()
  // begins the next call of a sequence (the evaluator's steps) without a gap.
  class Call {
   public:
    Call(Watchdog& watchdog, std::size_t place, std::int64_t step);
    ~Call();
    Call(const Call&) = delete;
    Call& operator=(const Call&) = delete;
    void restart(std::int64_t step);

   private:
    Watchdog& watchdog_;
    std::size_t place_;
  };

 private:
  struct Mark {
    std::atomic<std::int64_t> since_ns{kIdle};  // steady clock; kIdle between calls
    std::atomic<std::int64_t> step{0};
  };
  static constexpr std::int64_t kIdle = INT64_MIN;

  void begin(std::size_t place, std::int64_t step);
  void end(std::size_t place);
  void watch();
  std::string report(std::size_t place, double elapsed_s) const;

  double timeout_s_;
  std::vector<WatchedPlace> places_;
  std::deque<Mark> marks_;  // one per place; atomics, so neither copied nor moved
  std::function<void(const std::string&)> on_hang_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace ho2
