#pragma once
// Deadline monitor: classifies every deadline-bound event (an ALTER request answered, a
// sampler cycle) as met, near-miss or missed, keeps the worst ten, and raises a fault flag
// the safety logic polls without locks.
//
// Thread rule: record() and raise_fault() from the owner (the RT thread that serves the
// deadline); counters, fault(), worst() and summary readers from any one other thread.
// RT safe: no allocation, no lock.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "rt/core/clock.hpp"
#include "rt/core/latency_histogram.hpp"
#include "rt/core/mailbox.hpp"

namespace rac::rt {

enum class DeadlineOutcome : std::uint8_t { kMet, kNearMiss, kMissed };

/// One of the worst events: when it started and how much of its budget it used.
struct DeadlineRecord {
  std::uint64_t id = 0;  // e.g. the ALTER request's sequence number
  Nanos start = 0;       // clock time the event began
  Nanos used = 0;        // done - start
  Nanos budget = 0;      // deadline - start
};

struct DeadlineConfig {
  double near_miss_fraction = 0.5;  // used/budget above this is a near-miss
  int near_miss_streak_fault = 2;   // this many near-misses (or misses) in a row raise the fault
  int miss_streak_fault = 2;        // this many misses in a row raise the fault
};

class DeadlineMonitor {
 public:
  static constexpr int kWorst = 10;
  using WorstList = std::array<DeadlineRecord, kWorst>;  // sorted, worst first; used=0 unused

  explicit DeadlineMonitor(DeadlineConfig config = {}) noexcept;

  /// Owner thread. Classifies the event, updates counters, histogram and worst list.
  DeadlineOutcome record(std::uint64_t id, Nanos start, Nanos deadline, Nanos done) noexcept;
  /// Owner thread or any: raise the fault flag for an external reason (e.g. ALTER abort).
  void raise_fault() noexcept { fault_.store(true, std::memory_order_release); }
  /// Reader: clears the fault (after the operator's reset) and the streaks.
  void clear_fault() noexcept;

  [[nodiscard]] bool fault() const noexcept { return fault_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint64_t met() const noexcept { return met_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t near_misses() const noexcept {
    return near_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t missed() const noexcept {
    return missed_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t total() const noexcept { return met() + near_misses() + missed(); }
  /// Histogram of used time (done - start).
  [[nodiscard]] const LatencyHistogram& used() const noexcept { return used_; }
  /// The worst events so far, worst first. One reader thread only (a mailbox read).
  [[nodiscard]] WorstList worst() noexcept { return worst_box_.read(); }
  [[nodiscard]] const DeadlineConfig& config() const noexcept { return config_; }

  /// JSON object with counts, histogram summary and worst list. Not RT; reader thread only.
  [[nodiscard]] std::string to_json();

 private:
  void remember_if_worst(const DeadlineRecord& r) noexcept;

  DeadlineConfig config_;
  std::atomic<std::uint64_t> met_{0};
  std::atomic<std::uint64_t> near_{0};
  std::atomic<std::uint64_t> missed_{0};
  std::atomic<bool> fault_{false};
  std::atomic<bool> clear_streaks_{false};
  int near_streak_ = 0;  // owner only
  int miss_streak_ = 0;  // owner only
  LatencyHistogram used_;
  WorstList worst_{};  // owner's copy
  Mailbox<WorstList> worst_box_;
};

}  // namespace rac::rt
