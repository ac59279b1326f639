#pragma once
// A periodic loop paced by absolute sleeps on a Clock, with cyclictest-style bookkeeping.
//
// Each cycle: sleep until the planned start (absolute, so no drift accumulates), record the
// wake-up latency (actual - planned), run the body, record its work time. When a body
// overruns into the next period the overrun is counted and the schedule jumps to the next
// period boundary still ahead: missed periods are skipped, never run in a burst to catch up
// (a burst would hand the JR3 or VAL stale work at the wrong time).
//
// Thread rule: one PeriodicLoop is driven by one thread. Statistics may be read from any
// thread. RT safe after construction: no allocation, no lock.
#include <atomic>
#include <cstdint>

#include "rt/core/clock.hpp"
#include "rt/core/latency_histogram.hpp"

namespace rac::rt {

class PeriodicLoop {
 public:
  /// @param period  cycle length [ns], > 0
  /// @param first   planned start of the first cycle; by default one period from now
  PeriodicLoop(Clock& clock, Nanos period, Nanos first = -1) noexcept;

  /// Sleeps until the next planned start and records the wake-up latency.
  /// @return false if the clock was shut down (the loop should end).
  [[nodiscard]] bool wait_for_next_cycle() noexcept;
  /// Records the work time of the cycle just run and plans the next one (skipping periods
  /// already missed).
  void end_cycle() noexcept;

  /// Runs `body()` once per period until `stop` is set or the clock shuts down.
  template <typename Body>
  void run(const std::atomic<bool>& stop, Body&& body) {
    while (!stop.load(std::memory_order_acquire) && wait_for_next_cycle()) {
      body();
      end_cycle();
    }
  }

  [[nodiscard]] Nanos period() const noexcept { return period_; }
  [[nodiscard]] Nanos planned_start() const noexcept { return planned_; }
  [[nodiscard]] Nanos cycle_start() const noexcept { return woke_; }
  [[nodiscard]] std::uint64_t cycles() const noexcept { return cycles_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t skipped_periods() const noexcept {
    return skipped_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] const LatencyHistogram& wakeup_latency() const noexcept { return wakeup_; }
  [[nodiscard]] const LatencyHistogram& work_time() const noexcept { return work_; }
  [[nodiscard]] Clock& clock() const noexcept { return clock_; }

 private:
  Clock& clock_;
  Nanos period_;
  Nanos planned_;
  Nanos woke_ = 0;
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint64_t> skipped_{0};
  LatencyHistogram wakeup_;
  LatencyHistogram work_;
};

}  // namespace rac::rt
