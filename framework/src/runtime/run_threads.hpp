#pragma once
// The async mode's threads (framework/src/runtime/trainer.cpp): a group that is
// stopped and joined on every way out, and the lock an actor thread shares with the
// main thread.
#include <atomic>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace ho2 {

// Threads that are told to stop (`done`) and joined on every way out of a scope, an
// exception of the thread that owns them included.
class ThreadGroup {
 public:
  explicit ThreadGroup(std::atomic<bool>& done) : done_(done) {}
  ~ThreadGroup() {
    done_ = true;
    for (auto& t : threads_) t.join();
  }
  ThreadGroup(const ThreadGroup&) = delete;
  ThreadGroup& operator=(const ThreadGroup&) = delete;
  void spawn(std::function<void()> body) { threads_.emplace_back(std::move(body)); }

 private:
  std::atomic<bool>& done_;
  std::vector<std::thread> threads_;
};

// An actor's mutex: its thread holds it for all of each step, the main thread takes it
// between two steps (drains, checkpoints). After a step the actor waits while the main
// thread wants it: a plain mutex lets the actor take it again at once, which starves
// the main thread for as long as the simulator's steps are slow.
struct ActorLock {
  std::mutex mutex;
  std::atomic<bool> wanted{false};

  std::unique_lock<std::mutex> take() {
    wanted = true;
    std::unique_lock lock(mutex);
    wanted = false;
    return lock;
  }
  void let_main_thread_in() const {
    while (wanted.load()) std::this_thread::yield();
  }
};

}  // namespace ho2
