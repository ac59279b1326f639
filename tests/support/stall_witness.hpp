#pragma once
// A witness of the machine's own stalls: a SCHED_OTHER thread that asks to wake every
// millisecond and keeps its worst lateness. The pty's kernel worker runs SCHED_OTHER too, so
// when the witness was kept from a CPU for X ms, a frame in the pty may have been held as long;
// when it was not, a frame read late was read late by the code under test. Real-deadline tests
// use it to tell the machine's delay from the controller's without excusing the controller on
// a quiet machine.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

namespace rac::test {

class StallWitness {
 public:
  StallWitness()
      : thread_([this](const std::stop_token& stop) {
          using Clock = std::chrono::steady_clock;
          auto due = Clock::now();
          while (!stop.stop_requested()) {
            due += std::chrono::milliseconds(1);
            std::this_thread::sleep_until(due);
            const auto now = Clock::now();
            const long long late = std::chrono::nanoseconds(now - due).count();
            worst_.store(std::max(worst_.load(std::memory_order_relaxed), late),
                         std::memory_order_relaxed);
            due = std::max(due, now);  // a stall is measured once, not owed as a burst
          }
        }) {}

  /// Its worst wake-up lateness so far [ns].
  [[nodiscard]] long long worst_ns() const { return worst_.load(std::memory_order_relaxed); }

 private:
  std::atomic<long long> worst_{0};
  std::jthread thread_;  // last: it stops and joins before worst_ goes
};

}  // namespace rac::test
