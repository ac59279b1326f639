#pragma once
// A lock-step master for tests: owns a SimClock and advances it one 8 kHz period at a time,
// only when every registered participant (jr3sim, the test thread) is waiting. Before each
// advance it runs an optional per-tick callback (an in-process DSP step, a sampler cycle), so
// every tick is exactly one DSP sample and one sampler cycle, however loaded the machine is.
#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <thread>

#include "rt/core/shared_memory.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::test {

constexpr rt::Nanos kTick = 125'000;  // one 8 kHz sample [ns]

class LockStep {
 public:
  explicit LockStep(std::function<void(rt::Nanos)> per_tick = {})
      : name_(rt::unique_shm_name("jr3-clock")),
        clock_(rt::SimClock::create(name_)),
        per_tick_(std::move(per_tick)) {}
  ~LockStep() { stop(); }

  /// Starts advancing once `participants` threads are registered (bounded by `tries` polls).
  bool start(int participants, int tries = 5000) {
    for (int i = 0; i < tries && clock_.participants() < participants; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (clock_.participants() < participants) return false;
    thread_ = std::thread([this] { run(); });
    return true;
  }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    clock_.shut_down();
  }
  /// From a registered test thread: let `n` ticks pass.
  bool wait_ticks(std::int64_t n) { return clock_.sleep_until(clock_.now() + n * kTick); }

  rt::SimClock& clock() { return clock_; }
  const std::string& name() const { return name_; }
  std::uint64_t ticks() const { return ticks_.load(); }

 private:
  void run() {
    while (!stop_.load()) {
      if (!clock_.wait_until_quiescent(20 * rt::kNanosPerMilli)) continue;
      const rt::Nanos next = clock_.now() + kTick;
      if (per_tick_) per_tick_(next);
      clock_.advance_to(next);
      ticks_.fetch_add(1);
    }
  }
  std::string name_;
  rt::SimClock clock_;
  std::function<void(rt::Nanos)> per_tick_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> ticks_{0};
  std::thread thread_;
};

}  // namespace rac::test
