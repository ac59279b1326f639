#include "rt/core/periodic_loop.hpp"

namespace rac::rt {

PeriodicLoop::PeriodicLoop(Clock& clock, Nanos period, Nanos first) noexcept
    : clock_(clock), period_(period > 0 ? period : 1), planned_(first >= 0 ? first : clock.now() + period) {}

bool PeriodicLoop::wait_for_next_cycle() noexcept {
  if (!clock_.sleep_until(planned_)) return false;
  woke_ = clock_.now();
  wakeup_.record(woke_ - planned_);
  return true;
}

void PeriodicLoop::end_cycle() noexcept {
  const Nanos done = clock_.now();
  work_.record(done - woke_);
  cycles_.store(cycles_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  Nanos next = planned_ + period_;
  if (done >= next) {
    // Overrun: skip to the first boundary still ahead instead of bursting to catch up.
    const Nanos missed = (done - next) / period_ + 1;
    next += missed * period_;
    overruns_.store(overruns_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    skipped_.store(skipped_.load(std::memory_order_relaxed) + static_cast<std::uint64_t>(missed),
                   std::memory_order_relaxed);
  }
  planned_ = next;
}

}  // namespace rac::rt
