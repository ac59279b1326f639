#pragma once
// The one way every loop, timer and timeout in RAC reads time.
//
// Two implementations run the same binaries:
//  - RealClock: CLOCK_MONOTONIC, absolute clock_nanosleep. Latency and deadline figures come
//    only from this clock.
//  - SimClock: a lock-step clock in POSIX shared memory. A simulator (the master) advances it;
//    participants wait on it instead of sleeping. The master only advances once every
//    registered participant is waiting, so a simulated campaign is deterministic and runs as
//    fast as the CPUs allow.
//
// Time is an int64 count of nanoseconds (Nanos). Real time starts at an arbitrary epoch
// (boot); simulated time starts at 0 when the master creates the clock.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace rac::rt {

using Nanos = std::int64_t;

constexpr Nanos kNanosPerMicro = 1'000;
constexpr Nanos kNanosPerMilli = 1'000'000;
constexpr Nanos kNanosPerSecond = 1'000'000'000;

constexpr Nanos from_micros(double us) { return static_cast<Nanos>(us * 1e3); }
constexpr Nanos from_millis(double ms) { return static_cast<Nanos>(ms * 1e6); }
constexpr Nanos from_seconds(double s) { return static_cast<Nanos>(s * 1e9); }
constexpr double to_micros(Nanos ns) { return static_cast<double>(ns) / 1e3; }
constexpr double to_millis(Nanos ns) { return static_cast<double>(ns) / 1e6; }
constexpr double to_seconds(Nanos ns) { return static_cast<double>(ns) / 1e9; }

enum class ClockKind : std::uint8_t { kReal, kSim };

/// "real" or "sim", the spelling reports use.
std::string_view to_string(ClockKind kind) noexcept;

/// Abstract clock. Thread safety: every method may be called from any thread; none allocates,
/// none takes a lock. sleep_until() is the only blocking call.
class Clock {
 public:
  Clock() = default;
  Clock(const Clock&) = delete;
  Clock& operator=(const Clock&) = delete;
  virtual ~Clock() = default;

  /// Current time [ns]. Real-time safe.
  [[nodiscard]] virtual Nanos now() const noexcept = 0;

  /// Blocks until now() >= deadline (absolute) or the clock is shut down.
  /// @return false when the clock was shut down while waiting (the caller should stop).
  /// Real-time safe: no allocation, no lock; a futex wait (sim) or clock_nanosleep (real).
  virtual bool sleep_until(Nanos deadline) noexcept = 0;

  [[nodiscard]] virtual ClockKind kind() const noexcept = 0;
};

/// CLOCK_MONOTONIC with absolute sleeps (no drift from relative sleeps).
class RealClock final : public Clock {
 public:
  [[nodiscard]] Nanos now() const noexcept override;
  bool sleep_until(Nanos deadline) noexcept override;
  [[nodiscard]] ClockKind kind() const noexcept override { return ClockKind::kReal; }
};

/// The process-wide real clock.
RealClock& real_clock() noexcept;

}  // namespace rac::rt
