#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "rt/core/periodic_loop.hpp"
#include "rt/core/sim_clock.hpp"

using rac::rt::Nanos;
using rac::rt::SimClock;

TEST(SimClock, ParticipantsSeeEveryTickInLockStep) {
  SimClock master = SimClock::create(rac::rt::unique_shm_name("clock"));
  SimClock view = SimClock::open(master.name());  // as another process would
  constexpr Nanos kPeriod = 125'000;
  constexpr int kCycles = 2000;
  std::vector<Nanos> starts;
  starts.reserve(kCycles);
  std::atomic<bool> registered{false};
  std::thread participant([&] {
    auto reg = view.register_thread();
    registered = true;
    rac::rt::PeriodicLoop loop(view, kPeriod, kPeriod);
    for (int i = 0; i < kCycles && loop.wait_for_next_cycle(); ++i) {
      starts.push_back(loop.cycle_start());
      loop.end_cycle();
    }
  });
  while (!registered) std::this_thread::yield();
  // The master advances one simulated period at a time, only once the participant sleeps.
  for (int i = 1; i <= kCycles; ++i) {
    ASSERT_TRUE(master.wait_until_quiescent(5 * rac::rt::kNanosPerSecond));
    ASSERT_EQ(master.earliest_wake().value(), i * kPeriod);
    master.advance_to(i * kPeriod);
  }
  participant.join();
  ASSERT_EQ(starts.size(), static_cast<std::size_t>(kCycles));
  for (int i = 0; i < kCycles; ++i) EXPECT_EQ(starts[static_cast<std::size_t>(i)], (i + 1) * kPeriod);
  EXPECT_EQ(master.participants(), 0);
}

TEST(SimClock, ShutDownReleasesWaiters) {
  SimClock master = SimClock::create(rac::rt::unique_shm_name("clock"));
  bool result = true;
  std::thread waiter([&] { result = master.sleep_until(1'000'000'000); });
  master.shut_down();
  waiter.join();
  EXPECT_FALSE(result);
}

TEST(SimClock, QuiescenceTimesOutOnAStuckParticipant) {
  SimClock master = SimClock::create(rac::rt::unique_shm_name("clock"));
  auto reg = master.register_thread();  // registered but never sleeps
  EXPECT_FALSE(master.wait_until_quiescent(20 * rac::rt::kNanosPerMilli));
}

TEST(SimClock, OpenRejectsForeignSegment) {
  const auto name = rac::rt::unique_shm_name("foreign");
  auto m = rac::rt::Mapping::create_shm(name, sizeof(rac::rt::sim_clock_detail::Shared));
  EXPECT_THROW(SimClock::open(name), rac::rt::SharedMemoryError);
}

TEST(SimClock, RegisteringDoesNotDisturbASleepingParticipant) {
  SimClock master = SimClock::create(rac::rt::unique_shm_name("clock"));
  std::atomic<bool> asleep{false};
  std::thread sleeper([&] {
    auto reg = master.register_thread();
    asleep = true;
    (void)master.sleep_until(1000);
  });
  while (!asleep) std::this_thread::yield();
  ASSERT_TRUE(master.wait_until_quiescent(5 * rac::rt::kNanosPerSecond));
  std::thread late([&] {
    auto reg = master.register_thread();  // must not mark the sleeper as running
    (void)master.sleep_until(2000);
  });
  // Both now sleep; quiescence must be reached (it used to time out).
  EXPECT_TRUE(master.wait_until_quiescent(5 * rac::rt::kNanosPerSecond));
  master.advance_to(1000);
  ASSERT_TRUE(master.wait_until_quiescent(5 * rac::rt::kNanosPerSecond));
  master.advance_to(2000);
  sleeper.join();
  late.join();
}
