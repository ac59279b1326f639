#pragma once
// rac::cell::Sampler: the controller's 8 kHz JR3 sampler, one cycle per step().
//
// Each cycle reads the configured filter (default 3 = 31.25 Hz) through rac::jr3::Reader,
// applies the host-side steps (bias/tare, gravity compensation f_ref, optional sensor→tool
// transform), checks limits and faults, and publishes a WrenchSample:
//  - into telemetry(), an SPSC ring, every cycle (a full ring drops and counts);
//  - into latest(), a mailbox holding the newest sample with its flags;
//  - into the steady-state capture's feed while a capture is armed (steady_state_capture.hpp).
// Detection (wrench_sample.hpp flags):
//  - force limit: any |fx|,|fy|,|fz| >= force_limit or |mx|,|my|,|mz| >= moment_limit on the
//    compensated wrench latches kOverForceLimit in the same cycle — unless the sensor fault is
//    latched: a faulted sensor's numbers are not forces (a saturated channel reads the ADC
//    rail), and the fault already stops the arm; kOverForceNow still follows the reading;
//  - sensor fault (latched kSensorFault): count1 not advancing for stale_cycles cycles, or
//    count_x (the DSP's idle counter) stopping as long, or a DSP error bit (watchdog, memory,
//    CRC, sensor change), or saturation — raised in the cycle the condition is met (the stale
//    condition is met at the stale_cycles-th still cycle), well inside the 8 cycles asked.
//  - live bits (kStale, kDspError, kSaturated, kNearSaturation) follow the condition.
// Latches are cleared only by request_clear_latches() (the operator's acknowledgement).
//
// Threads: step() from the sampler thread only (one thread). request_*() from any one other
// thread (lock-free counters the next step picks up). telemetry()/latest() consumers from one
// other thread each. RT: step() never allocates, locks, logs or makes a syscall (the
// allocations are counted by tests/jr3/test_sampler.cpp, SamplerNoAlloc); it costs well under
// 2 µs (bench/jr3). Construction
// allocates the rings (setup time) and throws SamplerConfigError on a bad config.
#include <atomic>
#include <cstdint>

#include "io/jr3/data_area.hpp"
#include "io/jr3/reader.hpp"
#include "rt/cell/sampler/sampler_config.hpp"
#include "rt/cell/sampler/wrench_sample.hpp"
#include "rt/core/mailbox.hpp"
#include "rt/core/spsc_channel.hpp"

namespace rac::cell {

class Sampler {
 public:
  /// @throw SamplerConfigError
  Sampler(jr3::DataArea area, const SamplerConfig& config);
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;

  /// One sampler cycle at time `now` [ns] (the cycle's start on the sampler's clock).
  /// @return the published sample. Sampler thread only; RT safe.
  const WrenchSample& step(rt::Nanos now) noexcept;

  /// Any one non-RT thread: start a host-side tare (bias := mean of the next tare_samples
  /// readings minus gravity), and clear the two latches.
  void request_tare() noexcept { tare_requests_.fetch_add(1, std::memory_order_release); }
  void request_clear_latches() noexcept { clear_requests_.fetch_add(1, std::memory_order_release); }

  rt::SpscChannel<WrenchSample>& telemetry() noexcept { return telemetry_; }
  rt::Mailbox<WrenchSample>& latest() noexcept { return latest_; }

  // ---- the steady-state capture's feed (steady_state_capture.hpp uses these) ----
  rt::SpscChannel<WrenchSample>& capture_feed() noexcept { return capture_feed_; }
  void arm_capture(bool armed) noexcept { capture_armed_.store(armed, std::memory_order_release); }

  /// The reader, for setup-time DSP commands while step() is not running. Sampler thread.
  jr3::Reader& reader() noexcept { return reader_; }
  [[nodiscard]] const SamplerConfig& config() const noexcept { return config_; }
  /// Sampler thread (or after it stopped): the bias in use [lb, lb·in].
  [[nodiscard]] const jr3::Wrench& bias() const noexcept { return bias_; }
  /// Any thread: cycles run; tares completed.
  [[nodiscard]] std::uint64_t cycles() const noexcept {
    return cycles_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t tares_done() const noexcept {
    return tares_done_.load(std::memory_order_relaxed);
  }

 private:
  void take_requests() noexcept;
  std::uint32_t read_sensor() noexcept;
  std::uint32_t check_dsp_status() noexcept;
  jr3::Wrench compensate() noexcept;
  std::uint32_t check_limits(const jr3::Wrench& w) noexcept;
  void accumulate_tare() noexcept;
  void publish() noexcept;

  SamplerConfig config_;
  jr3::Reader reader_;
  rt::SpscChannel<WrenchSample> telemetry_;
  rt::SpscChannel<WrenchSample> capture_feed_;
  rt::Mailbox<WrenchSample> latest_;
  std::atomic<bool> capture_armed_{false};
  std::atomic<std::uint32_t> tare_requests_{0};
  std::atomic<std::uint32_t> clear_requests_{0};
  std::uint32_t tare_seen_ = 0;
  std::uint32_t clear_seen_ = 0;

  WrenchSample sample_;
  jr3::FilterReading reading_;
  jr3::Wrench raw_ = jr3::Wrench::Zero();  // latest good reading [lb, lb·in]
  jr3::Wrench bias_ = jr3::Wrench::Zero();
  jr3::Wrench tare_sum_ = jr3::Wrench::Zero();
  int tare_left_ = 0;
  bool have_count1_ = false;
  std::uint16_t last_count1_ = 0;
  std::uint16_t last_count_x_ = 0;
  int still_count1_ = 0;
  int still_count_x_ = 0;
  std::uint32_t latched_ = 0;
  std::atomic<std::uint64_t> cycles_{0};
  std::atomic<std::uint64_t> tares_done_{0};
};

}  // namespace rac::cell
