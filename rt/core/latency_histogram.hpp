#pragma once
// Fixed-bucket latency histogram: written by one real-time thread, read by any other.
//
// Buckets: 1 us wide up to 1 ms, 100 us wide up to 10 ms, 1 ms wide up to 100 ms, then one
// overflow bucket (max still records the exact worst value). 1,181 counters, no allocation
// after construction. The writer updates each counter with a relaxed load+store (it is the
// only writer, so no locked instruction is needed); a reader's snapshot() sums its own copy
// of the buckets, so its count and percentiles always agree with each other even while the
// writer goes on.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "rt/core/clock.hpp"

namespace rac::rt {

/// Percentiles of a histogram snapshot, all in microseconds. Bucketed values are reported at
/// the bucket's upper edge (a conservative reading); min and max are exact.
struct LatencySummary {
  std::uint64_t count = 0;
  double min_us = 0;
  double mean_us = 0;
  double p50_us = 0;
  double p99_us = 0;
  double p999_us = 0;
  double p9999_us = 0;
  double max_us = 0;

  /// `{"count":..,"min":..,"mean":..,"p50":..,"p99":..,"p999":..,"p9999":..,"max":..}`. Not RT.
  [[nodiscard]] std::string to_json() const;
  /// One human line: "n=.. min=.. p50=.. p99=.. p99.9=.. max=.. us". Not RT.
  [[nodiscard]] std::string to_text() const;
};

class LatencyHistogram {
 public:
  static constexpr int kFineBuckets = 1000;    // [0, 1 ms) by 1 us
  static constexpr int kMediumBuckets = 90;    // [1, 10 ms) by 100 us
  static constexpr int kCoarseBuckets = 90;    // [10, 100 ms) by 1 ms
  static constexpr int kBuckets = kFineBuckets + kMediumBuckets + kCoarseBuckets + 1;

  LatencyHistogram() = default;
  LatencyHistogram(const LatencyHistogram&) = delete;
  LatencyHistogram& operator=(const LatencyHistogram&) = delete;

  /// Writer thread only (one thread per histogram). RT safe: wait-free, no allocation.
  /// Negative values (a sim clock can wake exactly on time) count as 0.
  void record(Nanos value) noexcept;

  /// Any thread. Not RT (computes percentiles over all buckets: ~1 us).
  [[nodiscard]] LatencySummary summary() const noexcept;

  /// Writer thread only, or while the writer is stopped.
  void reset() noexcept;

  /// Bucket index for a value and the upper edge of a bucket [ns]; exposed for tests.
  static int bucket_of(Nanos value) noexcept;
  static Nanos upper_edge(int bucket) noexcept;

 private:
  static void bump(std::atomic<std::uint64_t>& c, std::uint64_t by = 1) noexcept {
    c.store(c.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
  }
  std::array<std::atomic<std::uint64_t>, kBuckets> buckets_{};
  std::atomic<std::int64_t> min_{INT64_MAX};
  std::atomic<std::int64_t> max_{0};
  std::atomic<std::uint64_t> sum_{0};
};

}  // namespace rac::rt
