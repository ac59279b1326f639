// Proves the real-time mechanism allocates nothing once running: a periodic loop that moves
// data through an SPSC channel and a mailbox, with a deadline monitor and histograms, counted
// by the replaced operator new on the loop's own thread.
#include <gtest/gtest.h>

#include <thread>

#include "rt/core/clock.hpp"
#include "rt/core/deadline_monitor.hpp"
#include "rt/core/mailbox.hpp"
#include "rt/core/periodic_loop.hpp"
#include "rt/core/spsc_channel.hpp"
#include "tests/support/alloc_counter.hpp"

namespace {
struct Sample {
  std::uint64_t seq;
  double wrench[6];
};
}  // namespace

TEST(RtNoAlloc, LoopChannelsAndMonitorAllocateNothingAfterStartUp) {
  rac::rt::SpscChannel<Sample> ring(4096);
  rac::rt::Mailbox<Sample> latest;
  rac::rt::DeadlineMonitor monitor;
  std::atomic<bool> stop{false};
  std::uint64_t loop_allocations = ~0ull;
  std::uint64_t cycles = 0;
  std::thread rt_thread([&] {
    rac::rt::PeriodicLoop loop(rac::rt::real_clock(), 20'000);  // 50 kHz: many cycles quickly
    const rac::test::AllocationScope scope;  // start counting after set-up
    loop.run(stop, [&] {
      const Sample s{loop.cycles(), {1, 2, 3, 4, 5, 6}};
      (void)ring.try_push(s);
      latest.publish(s);
      monitor.record(s.seq, loop.cycle_start(), loop.cycle_start() + 20'000, rac::rt::real_clock().now());
      if (loop.cycles() >= 5000) stop = true;
    });
    loop_allocations = scope.count();
    cycles = loop.cycles();
  });
  std::uint64_t drained = 0;
  while (!stop) {
    while (ring.try_pop()) ++drained;
    std::this_thread::yield();
  }
  rt_thread.join();
  EXPECT_GE(cycles, 5000u);
  EXPECT_EQ(loop_allocations, 0u);
  EXPECT_GT(drained, 0u);
}
