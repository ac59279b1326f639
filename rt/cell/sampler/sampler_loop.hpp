#pragma once
// rac::cell::SamplerLoop: runs a Sampler once per period (8 kHz) on its own real-time thread,
// paced by rac::rt::PeriodicLoop on a rac::rt::Clock. On a SimClock the thread registers as a
// lock-step participant, so the simulator advances time only once the sampler has run.
//
// Threads: start()/stop() from one controlling (non-RT) thread. The loop thread configures
// itself (name, CPU, SCHED_FIFO; a refused priority is reported by RtThread, not fatal) and
// then allocates nothing. stop() blocks until the thread has ended.
#include <atomic>
#include <optional>

#include "rt/cell/sampler/sampler.hpp"
#include "rt/core/clock.hpp"
#include "rt/core/periodic_loop.hpp"
#include "rt/core/realtime_thread.hpp"

namespace rac::cell {

struct SamplerLoopSetup {
  rt::ThreadSetup thread{"rac-sampler", -1, 80, 64 * 1024};
  rt::Nanos period = 125 * rt::kNanosPerMicro;  // 8 kHz, the DSP's sample rate
};

class SamplerLoop {
 public:
  SamplerLoop() = default;
  SamplerLoop(const SamplerLoop&) = delete;
  SamplerLoop& operator=(const SamplerLoop&) = delete;
  ~SamplerLoop() { stop(); }

  /// Starts the thread; returns once its set-up is done (report() is valid then).
  /// @throw std::runtime_error when the SimClock has no free participant slot.
  void start(Sampler& sampler, rt::Clock& clock, const SamplerLoopSetup& setup = {});
  /// Asks the loop to end after its current cycle and joins it. Idempotent.
  void stop();

  [[nodiscard]] const rt::SetupReport& report() const noexcept { return thread_.report(); }
  /// The loop's statistics (wake-up latency, work time, overruns); valid after start().
  [[nodiscard]] const rt::PeriodicLoop* loop() const noexcept {
    return ready_.load(std::memory_order_acquire) ? &*loop_ : nullptr;
  }

 private:
  rt::RtThread thread_;
  std::optional<rt::PeriodicLoop> loop_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> ready_{false};
};

}  // namespace rac::cell
