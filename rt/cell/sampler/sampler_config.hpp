#pragma once
// Configuration of the 8 kHz JR3 sampler and of the NNC's steady-state capture, with the
// defaults BRIEF gives. validate() throws SamplerConfigError naming the field and the reason.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>

#include "io/jr3/memory_map.hpp"
#include "rt/core/clock.hpp"

namespace rac::cell {

class SamplerConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// BRIEF's minimum settle budget: 300 transient + 28 ALTER + 32 filter + 2 sensor [ms].
constexpr rt::Nanos kMinimumSettle = 362 * rt::kNanosPerMilli;

struct SamplerConfig {
  int filter = 3;                          // JR3 filter index: 3 = 31.25 Hz
  int stale_cycles = 40;                   // count1 (or count_x) still this many cycles → stale
                                           // (40 cycles: 5 ms on schedule). Counted in cycles, not
                                           // time: a stall that stops the sampler too is no news.
  double force_limit_lb = 15.0;            // any |f| >= this latches kOverForceLimit
  double moment_limit_lbin = 15.0;         // any |m| >= this latches kOverForceLimit
  int read_retries = 8;                    // torn-read attempts per cycle
  std::size_t telemetry_capacity = 16384;  // samples (2 s at 8 kHz)
  std::size_t capture_capacity = 16384;    // samples of the capture feed
  int tare_samples = 400;                  // host-side tare: mean over this many cycles (50 ms)
  /// Gravity compensation f_ref: the tool's weight as the sensor sees it [lb, lb·in].
  jr3::Wrench gravity = jr3::Wrench::Zero();
  /// Optional sensor→tool transform applied on the host (when the DSP does not do it).
  std::optional<jr3::WrenchMatrix> sensor_to_tool;

  /// @throw SamplerConfigError
  void validate() const;
};

struct CaptureConfig {
  rt::Nanos settle = 500 * rt::kNanosPerMilli;  // wait after the move before the window
  std::size_t window = 400;                     // samples in the mean (50 ms at 8 kHz)
  bool adaptive = false;                        // end the wait once the reading is steady
  double steady_spread = 0.05;                  // max standard deviation [lb or lb·in]
  /// Adaptive mode: the samples the steadiness test looks at (800 = 100 ms at 8 kHz). It
  /// must span a full period of the arm's lowest mode (the simulated cell's 10 Hz): a
  /// shorter look can sit on a crest of the ringing, see a small spread and end the wait
  /// with the reading still a ring's amplitude away from its static value.
  std::size_t steady_span = 800;
  rt::Nanos max_wait = 3 * rt::kNanosPerSecond;  // give up (result not steady)
  rt::Nanos poll = rt::kNanosPerMilli;           // how often the waiting thread looks
  rt::Nanos window_time = 0;  // the window's length in time (samples / rate) [ns], for aligning

  /// settle >= kMinimumSettle unless adaptive; window >= 2, steady_span >= window; spreads and
  /// times positive.
  /// @throw SamplerConfigError
  void validate() const;
};

}  // namespace rac::cell
