#include "watchdog.hpp"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <sstream>

namespace ho2 {
namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

Watchdog::Watchdog(double timeout_s, std::vector<WatchedPlace> places, std::function<void(const std::string&)> on_hang)
    : timeout_s_(timeout_s), places_(std::move(places)), marks_(places_.size()), on_hang_(std::move(on_hang)) {
  if (timeout_s_ > 0) thread_ = std::thread([this] { watch(); });
}

Watchdog::~Watchdog() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

Watchdog::Call::Call(Watchdog& watchdog, std::size_t place, std::int64_t step) : watchdog_(watchdog), place_(place) {
  watchdog_.begin(place_, step);
}

Watchdog::Call::~Call() { watchdog_.end(place_); }

void Watchdog::Call::restart(std::int64_t step) { watchdog_.begin(place_, step); }

void Watchdog::begin(std::size_t place, std::int64_t step) {
  Mark& m = marks_[place];
  m.step.store(step, std::memory_order_relaxed);
  m.since_ns.store(now_ns(), std::memory_order_release);  // after the step: the watcher reads them in this order
}

void Watchdog::end(std::size_t place) { marks_[place].since_ns.store(kIdle, std::memory_order_release); }

// Checks the marks a few times per timeout (at least once a second), so a hang is
// reported within 1.25 timeouts, or a second past one.
void Watchdog::watch() {
  const auto period = std::chrono::duration<double>(std::clamp(timeout_s_ / 4, 0.01, 1.0));
  const auto limit_ns = static_cast<std::int64_t>(timeout_s_ * 1e9);
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, period, [this] { return stopping_; })) {
    const std::int64_t now = now_ns();
    for (std::size_t i = 0; i < marks_.size(); ++i) {
      const std::int64_t since = marks_[i].since_ns.load(std::memory_order_acquire);
      if (since != kIdle && now - since > limit_ns) {
        on_hang_(report(i, static_cast<double>(now - since) * 1e-9));
        return;
      }
    }
  }
}

std::string Watchdog::report(std::size_t place, double elapsed_s) const {
  const WatchedPlace& p = places_[place];
  std::ostringstream out;
  out << p.who << " at " << p.step_name << ' ' << marks_[place].step.load(std::memory_order_relaxed) << ": " << p.call
      << " has not returned after " << std::fixed << std::setprecision(1) << elapsed_s;
  out << std::defaultfloat << std::setprecision(6) << " s (runner.step_timeout_s = " << timeout_s_ << ")";
  return out.str();
}

}  // namespace ho2
