#pragma once
// The desk's tap on the cell: a CellObserver (cell_controller.hpp) that turns what the
// controller's threads already produce into what a browser can draw.
//
//   drain thread  ── on_sample (every telemetry sample) ──► min/max bucket ──► SPSC ring ─┐
//   any non-RT    ── on_event / on_step / on_insertion ──► JSON messages (bounded queue) ┤
//                                                                    desk thread: take_*()┘
// The RT threads are never touched: the sampler's samples reach on_sample through the drain
// thread's own pop of the telemetry ring. on_sample allocates nothing and takes no lock: the
// bucket ring (rt::SpscChannel) is preallocated, and a full ring drops (and counts) buckets,
// so a stalled desk never holds up the drain.
//
// Decimation: every `bucket` of sample time (10 ms: 100 Hz, from 8 kHz or the simulated clock's
// 1 kHz) becomes one WrenchBucket holding the min and max of each channel, so a spike a single
// sample long still reaches the plot.
#include <array>
#include <cstdint>
#include <deque>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "rt/cell/controller/cell_controller.hpp"
#include "rt/core/spsc_channel.hpp"

namespace rac::cell::desk {

/// Channels of a bucket: fx fy fz [lb], mx my mz [lb·in], and F (the NNC's magnitude over all
/// six, BRIEF "Every insertion").
inline constexpr std::size_t kDeskChannels = 7;

struct WrenchBucket {
  rt::Nanos t = 0;  // start of the bucket on the sampler's clock [ns]
  std::array<float, kDeskChannels> lo{};
  std::array<float, kDeskChannels> hi{};
  std::uint32_t flags = 0;  // OR of the samples' sample_flag bits
  std::uint32_t samples = 0;
};

class DeskFeed final : public CellObserver {
 public:
  static constexpr std::size_t kRingBuckets = 4096;  // 40 s of buckets at 100 Hz
  static constexpr std::size_t kMaxMessages = 512;   // queued JSON messages (oldest dropped)
  static constexpr std::size_t kMaxRows = 1000;      // campaign rows kept for a late browser
  static constexpr std::size_t kMaxEvents = 50;      // recent events kept for a late browser

  explicit DeskFeed(rt::Nanos bucket = 10 * rt::kNanosPerMilli);

  // CellObserver
  void on_sample(const WrenchSample& sample) noexcept override;  // drain thread
  void on_event(const std::string& line) override;
  void on_step(const StepView& step) override;
  void on_insertion(const InsertionReport& report) override;

  /// Desk thread only (the ring's one consumer): completed buckets, oldest first, up to
  /// out.size(). @return how many were written.
  std::size_t take_buckets(std::span<WrenchBucket> out) noexcept;
  /// Desk thread: the JSON messages queued since the last call.
  [[nodiscard]] std::vector<std::string> take_messages();
  /// What a newly connected browser needs beside the wrench history: the campaign rows so
  /// far, the latest step and knowledge base, recent events (JSON messages, oldest first).
  [[nodiscard]] std::vector<std::string> history() const;

  [[nodiscard]] rt::Nanos bucket_width() const noexcept { return width_; }
  /// Buckets lost because the desk thread did not keep up (any thread).
  [[nodiscard]] std::uint64_t dropped_buckets() const noexcept {
    return dropped_.load(std::memory_order_relaxed);
  }

 private:
  void queue(std::string message);  // under mutex_

  const rt::Nanos width_;
  rt::SpscChannel<WrenchBucket> ring_{kRingBuckets};
  WrenchBucket open_{};  // drain thread: the bucket being filled
  bool has_open_ = false;
  std::atomic<std::uint64_t> dropped_{0};

  mutable std::mutex mutex_;  // never taken on an RT thread (on_sample does not lock)
  std::deque<std::string> messages_;
  std::deque<std::string> rows_;
  std::deque<std::string> events_;
  std::string last_step_;
  std::string last_kb_;
  std::string last_change_ = "none yet";
};

}  // namespace rac::cell::desk
