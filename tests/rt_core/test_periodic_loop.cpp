#include <gtest/gtest.h>

#include "rt/core/periodic_loop.hpp"

namespace {
// A clock the test moves by hand: sleep_until jumps to the deadline plus a chosen latency,
// so loop bookkeeping is checked in exact nanoseconds, independent of the machine's load.
class ManualClock final : public rac::rt::Clock {
 public:
  rac::rt::Nanos t = 0;
  rac::rt::Nanos latency = 0;
  [[nodiscard]] rac::rt::Nanos now() const noexcept override { return t; }
  bool sleep_until(rac::rt::Nanos d) noexcept override {
    if (t < d) t = d + latency;
    return true;
  }
  [[nodiscard]] rac::rt::ClockKind kind() const noexcept override { return rac::rt::ClockKind::kSim; }
};
}  // namespace

TEST(PeriodicLoop, RecordsWakeupLatencyAgainstThePlannedStart) {
  ManualClock c;
  c.latency = 7'000;
  rac::rt::PeriodicLoop loop(c, 125'000, 125'000);
  ASSERT_TRUE(loop.wait_for_next_cycle());
  EXPECT_EQ(loop.cycle_start(), 132'000);
  loop.end_cycle();
  EXPECT_EQ(loop.planned_start(), 250'000);  // absolute schedule: latency does not drift it
  const auto s = loop.wakeup_latency().summary();
  EXPECT_EQ(s.count, 1u);
  EXPECT_DOUBLE_EQ(s.max_us, 7.0);
}

TEST(PeriodicLoop, OverrunSkipsMissedPeriodsInsteadOfBursting) {
  ManualClock c;
  rac::rt::PeriodicLoop loop(c, 100, 100);
  ASSERT_TRUE(loop.wait_for_next_cycle());  // t = 100
  c.t = 100 + 350;                          // work took 3.5 periods
  loop.end_cycle();
  EXPECT_EQ(loop.overruns(), 1u);
  EXPECT_EQ(loop.skipped_periods(), 3u);     // 200, 300, 400 were missed
  EXPECT_EQ(loop.planned_start(), 500);      // next boundary still ahead
  ASSERT_TRUE(loop.wait_for_next_cycle());
  loop.end_cycle();
  EXPECT_EQ(loop.overruns(), 1u);
  EXPECT_EQ(loop.cycles(), 2u);
}

TEST(PeriodicLoop, RunStopsWhenAsked) {
  ManualClock c;
  rac::rt::PeriodicLoop loop(c, 10, 10);
  std::atomic<bool> stop{false};
  int n = 0;
  loop.run(stop, [&] {
    if (++n == 50) stop = true;
  });
  EXPECT_EQ(n, 50);
  EXPECT_EQ(loop.cycles(), 50u);
  EXPECT_EQ(c.now(), 500);
}
