#pragma once
// Run-time faults of the JR3 inside cellsim: the supervisor line's SENSOR command.
//
//   SENSOR FREEZE <ms>              the DSP stops for <ms> of sensor time: no data, no count1..
//                                   count6, no count_x (the host sees the sensor stale), no
//                                   command words; then it goes on where it stopped
//   SENSOR SATURATE <axis> [<ms>]   that channel's ADC is held at its rail: the DSP clips its
//                                   data and sets the channel's saturation error bit (and the
//                                   near-saturation warning), as the real JR3 does; for <ms>,
//                                   or until SENSOR CLEAR
//   SENSOR DRIFT <lb> [<axis>]      the sensor's offset moves by <lb> (lb·in on a moment axis)
//                                   on <axis> (default fz) in one sample: the 24 h thermal
//                                   drift of BRIEF, compressed between two insertions, so the
//                                   next free-space re-bias sees it
//   SENSOR CLEAR                    ends a freeze and every saturation, removes all drift
// <axis> is fx fy fz mx my mz; <ms> is 0 < ms <= 60000. Sensor time is counted in the DSP's
// 8 kHz samples, so it is simulated time on the lock-step clock and real time on the real one.
// A bad line is answered "*Invalid argument* ..." naming what was wrong, and changes nothing.
//
// Threads: command() on VAL's thread (the supervisor hook) only parses and queues a request
// (lock-free SPSC); before_sample() on the one thread that steps the DSP applies it before
// the next sample and runs the timers. before_sample() allocates nothing and never blocks.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/jr3/dsp_emulator.hpp"
#include "rt/core/spsc_channel.hpp"

namespace rac::sim {

/// One SENSOR request, parsed.
struct DspFaultRequest {
  enum class Kind : std::uint8_t { kFreeze, kSaturate, kDrift, kClear };
  Kind kind = Kind::kClear;
  int axis = 2;               // 0..5 = fx..mz
  std::uint64_t samples = 0;  // freeze / saturate duration in 8 kHz samples, 0 = until CLEAR
  double amount = 0;          // drift [lb or lb·in]
};

class DspFaultInjector {
 public:
  /// The SENSOR command's reply lines ('*' first: refused). VAL's thread. Allocates.
  std::vector<std::string> command(std::string_view args);

  /// Before every dsp.step(): applies queued requests and ends timed faults. DSP thread. RT safe.
  void before_sample(jr3::DspEmulator& dsp) noexcept;

  /// Requests dropped because the DSP thread fell behind (should stay 0).
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  void apply(const DspFaultRequest& r, jr3::DspEmulator& dsp) noexcept;
  void clear(jr3::DspEmulator& dsp) noexcept;
  void run_timers(jr3::DspEmulator& dsp) noexcept;

  static constexpr std::uint64_t kUntilCleared = ~std::uint64_t{0};

  rt::SpscChannel<DspFaultRequest> requests_{32};
  std::uint64_t dropped_ = 0;  // VAL's thread
  // DSP thread only: samples left of each timed fault (0 = off, kUntilCleared = no end).
  std::uint64_t freeze_left_ = 0;
  std::array<std::uint64_t, 6> saturate_left_{};
  jr3::Wrench pending_drift_ = jr3::Wrench::Zero();  // goes in at the next processed sample
  bool drift_ramp_ = false;                          // the drift rate is on for this sample
};

}  // namespace rac::sim
