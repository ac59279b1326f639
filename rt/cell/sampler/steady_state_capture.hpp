#pragma once
// The NNC's "spatial pattern": the steady F/T reading after a move (BRIEF: wait for the
// transient to settle, then read the final value).
//
// Design (no lock between the RT sampler and the NNC worker): the capture owns a preallocated
// window and consumes the sampler's capture feed, a dedicated SPSC channel the sampler only
// fills while a capture is armed (so between moves it costs the sampler one relaxed load).
// capture() arms the feed, throws away anything older than its start, and waits on the
// rac::rt::Clock (real or simulated) in `poll` steps:
//  - fixed mode: samples taken at or after start + settle fill the window; when it holds
//    `window` samples the result is their mean and standard deviation (kSettled);
//  - adaptive mode: every sample since the start goes through the sliding window and through a
//    longer sliding span (steady_span, a full period of the arm's lowest mode); as soon as
//    both are full, trusted, and their largest standard deviations are under steady_spread
//    the wait ends early (kAdaptive) with the window's mean; otherwise it ends like fixed
//    mode at settle + window. The window alone is too short a look: on a crest of the
//    ringing its spread is small while its mean is still off by the ring's amplitude;
//  - after max_wait without a full window: kTimeout, steady = false.
// `steady` says whether the spread is under steady_spread and no untrusted flag was seen.
//
// Threads: one non-RT thread (the NNC worker) calls capture(); it blocks (sleeps on the clock)
// and allocates nothing after construction. One capture per sampler at a time.
#include <cstdint>
#include <string>
#include <vector>

#include "rt/cell/sampler/sampler.hpp"
#include "rt/core/clock.hpp"

namespace rac::cell {

/// When VAL's ALTER requests come (the link status): the capture ends its fixed wait just
/// early enough for the command that follows it to catch the next request, instead of just
/// missing it and waiting a whole period (see capture()).
struct RequestGrid {
  rt::Nanos last_request = 0;  // clock time of a request [ns]
  rt::Nanos period = 0;        // VAL's period [ns]; 0: no alignment
  rt::Nanos margin = 0;        // time the caller needs from the capture's end to its command
};

struct SpatialPattern {
  enum class End : std::uint8_t { kSettled, kAdaptive, kTimeout };
  jr3::Wrench mean = jr3::Wrench::Zero();    // [lb, lb·in]
  jr3::Wrench spread = jr3::Wrench::Zero();  // standard deviation over the window
  double max_spread = 0;                     // largest of spread
  std::size_t samples = 0;                   // samples in the window
  rt::Nanos waited = 0;                      // from the call to the end [ns]
  rt::Nanos shaved = 0;                      // taken off the settle to meet a request [ns]
  std::uint32_t flags = 0;                   // OR of the window's sample flags
  bool steady = false;
  End end = End::kTimeout;
};

/// How long the reads of one insertion waited after their moves (issue #12's settle
/// distribution): percentiles of SpatialPattern::waited, and how each read ended.
struct SettleFigures {
  int reads = 0;
  double min_ms = 0, p10_ms = 0, p50_ms = 0, p90_ms = 0, max_ms = 0;
  int adaptive = 0;  // ended early, steady (End::kAdaptive)
  int fixed = 0;     // waited the fixed settle (End::kSettled)
  int timeout = 0;   // never steady within max_wait (End::kTimeout)
  int shaved = 0;    // shortened to meet the next ALTER request
};

/// "settle: n=45 min=.. p10=.. p50=.. p90=.. max=.. ms; adaptive=40 settled=5 timeout=0
/// shaved=12" (the log's line).
std::string describe(const SettleFigures& f);

class SteadyStateCapture {
 public:
  /// @throw SamplerConfigError on a bad config. Allocates the window (setup time).
  SteadyStateCapture(Sampler& sampler, rt::Clock& clock, const CaptureConfig& config);

  /// Blocks until the pattern is taken (see above). Call right after the move ends.
  /// With a request grid, the fixed wait (settle + window) that would end less than
  /// `margin` before a request, or just after one (within `margin`), ends `margin` before
  /// that request instead: the settle is at most 2 x `margin` shorter, and the command that
  /// follows catches that request instead of waiting a period for the next. With margin 0
  /// (the simulated clock, where the caller's work takes no time) nothing changes.
  SpatialPattern capture(const RequestGrid& grid = {}) noexcept;

  [[nodiscard]] const CaptureConfig& config() const noexcept { return config_; }

 private:
  void drain_old() noexcept;
  void add(const WrenchSample& s) noexcept;
  void summarise(SpatialPattern& out) const noexcept;
  [[nodiscard]] bool span_steady() const noexcept;
  [[nodiscard]] rt::Nanos shave_for(const RequestGrid& grid, rt::Nanos settled) const noexcept;

  Sampler& sampler_;
  rt::Clock& clock_;
  CaptureConfig config_;
  std::vector<WrenchSample> window_;  // ring of config_.window samples, preallocated
  std::size_t head_ = 0;
  std::size_t filled_ = 0;
  std::vector<jr3::Wrench> span_;  // ring of config_.steady_span readings (adaptive), preallocated
  std::size_t span_head_ = 0;
  std::size_t span_filled_ = 0;
};

}  // namespace rac::cell
