#pragma once
// The sampler's thread: the 8 kHz PeriodicLoop that runs Sampler::step() and evaluates the
// safety table (rt/cell/safety/safety_table.hpp, evaluate_cycle) once per cycle: it trips the
// sample's causes (a force or moment at its limit, a sensor fault) and the ALTER link's (the
// scheduler's fault flag), and keeps the ALTER scheduler's safe state what the active causes'
// rows ask (zero increments within one sampler cycle of a trip, 125 us, far inside one 28 ms
// ALTER period).
//
// It also keeps the largest |F| seen since the worker last asked (the force during a move:
// the original only looked after it).
//
// Threads: start()/stop() from the controller; peak readers from the NNC worker. The loop
// itself allocates nothing, locks nothing and logs nothing.
#include <atomic>
#include <cstdint>
#include <optional>

#include "rt/cell/alter/alter_scheduler.hpp"
#include "rt/cell/safety/safety.hpp"
#include "rt/cell/sampler/sampler.hpp"
#include "rt/core/clock.hpp"
#include "rt/core/periodic_loop.hpp"
#include "rt/core/realtime_thread.hpp"

namespace rac::cell {

class SamplerThread {
 public:
  SamplerThread(Sampler& sampler, rt::Clock& clock, Safety& safety, AlterScheduler* alter,
                double rate_hz);
  SamplerThread(const SamplerThread&) = delete;
  SamplerThread& operator=(const SamplerThread&) = delete;
  ~SamplerThread() { stop(); }

  rt::SetupReport start(const rt::ThreadSetup& setup);
  void stop();

  /// Worker: starts a new peak window. The next sampler cycle zeroes the peak.
  void reset_peak() noexcept { peak_reset_.fetch_add(1, std::memory_order_release); }
  /// Worker: the largest |F| since reset_peak() [lb & lb·in mixed, as F is].
  [[nodiscard]] double peak() const noexcept { return peak_.load(std::memory_order_acquire); }
  /// The loop's figures (any thread).
  [[nodiscard]] const rt::PeriodicLoop* loop() const noexcept { return loop_ ? &*loop_ : nullptr; }

 private:
  void cycle() noexcept;
  Sampler& sampler_;
  rt::Clock& clock_;
  Safety& safety_;
  AlterScheduler* alter_;
  rt::Nanos period_;
  std::optional<rt::PeriodicLoop> loop_;
  rt::RtThread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint32_t> peak_reset_{0};
  std::uint32_t peak_reset_seen_ = 0;
  std::atomic<double> peak_{0};
};

}  // namespace rac::cell
