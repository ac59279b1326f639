#include "rt/core/clock.hpp"

#include <cerrno>
#include <ctime>

namespace rac::rt {

std::string_view to_string(ClockKind kind) noexcept {
  return kind == ClockKind::kReal ? "real" : "sim";
}

Nanos RealClock::now() const noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Nanos>(ts.tv_sec) * kNanosPerSecond + ts.tv_nsec;
}

bool RealClock::sleep_until(Nanos deadline) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline / kNanosPerSecond);
  ts.tv_nsec = static_cast<long>(deadline % kNanosPerSecond);
  // clock_nanosleep returns the error (it does not set errno); EINTR means a signal: go on
  // sleeping to the same absolute deadline.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  return true;
}

RealClock& real_clock() noexcept {
  static RealClock clock;
  return clock;
}

}  // namespace rac::rt
