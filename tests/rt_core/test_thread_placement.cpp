// What the kernel gave each thread (rt/core/thread_placement.hpp), and a thread's run delay
// (rt/core/run_delay.hpp): read back from /proc, so these check against the kernel itself.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "rt/core/realtime_thread.hpp"
#include "rt/core/run_delay.hpp"
#include "rt/core/thread_placement.hpp"

namespace rac::rt {
namespace {

TEST(ThreadPlacement, CpuListsAreWrittenAsRanges) {
  EXPECT_EQ(cpu_list({0}), "0");
  EXPECT_EQ(cpu_list({0, 1}), "0-1");
  EXPECT_EQ(cpu_list({0, 2, 3, 4, 7}), "0,2-4,7");
  EXPECT_EQ(cpu_list({}), "");
}

TEST(ThreadPlacement, AThreadShowsTheCpuAndPolicyItWasGiven) {
  std::atomic<bool> done{false};
  RtThread t;
  t.start({"rac-placed", 0, 7, 0}, [&] {
    while (!done.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  const bool fifo = t.report().scheduler.ok;
  std::optional<ThreadPlacement> found;
  for (const auto& p : read_thread_placement()) {
    if (p.name == "rac-placed") found = p;
  }
  done = true;
  t.join();
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->allowed, "0");
  EXPECT_EQ(found->last_cpu, 0);
  if (fifo) {
    EXPECT_EQ(found->policy, "SCHED_FIFO");
    EXPECT_EQ(found->priority, 7);
    EXPECT_EQ(found->to_token(), "rac-placed:cpu0/0:fifo7");
  } else {
    EXPECT_EQ(found->policy, "SCHED_OTHER");
    EXPECT_EQ(found->to_token(), "rac-placed:cpu0/0:other");
  }
}

TEST(ThreadPlacement, AProcessThatIsGoneHasNoThreads) {
  EXPECT_TRUE(read_thread_placement(999999999).empty());
}

TEST(RunDelay, AThreadKeptFromItsCpuSeesItsRunDelayGrow) {
  // Two threads on one CPU: the waiter sleeps briefly while the other spins; when it wakes it
  // must wait for the spinner's time slice (normal scheduling) or all of it (SCHED_FIFO above).
  std::atomic<bool> go{false}, done{false};
  std::atomic<Nanos> grew{-1};
  std::atomic<bool> available{true};
  RtThread spinner;
  spinner.start({"spinner", 0, 0, 0}, [&] {
    while (!go.load()) std::this_thread::yield();
    const Nanos end = real_clock().now() + 30 * kNanosPerMilli;
    while (real_clock().now() < end) {
    }
    done = true;
  });
  RtThread waiter;
  waiter.start({"waiter", 0, 0, 0}, [&] {
    RunDelayProbe probe;
    available = probe.available();
    const Nanos before = probe.read();
    go = true;
    while (!done.load()) {
      // Runnable all the time: every moment the spinner holds the CPU counts as run delay.
    }
    grew = probe.read() - before;
  });
  spinner.join();
  waiter.join();
  if (!available.load()) GTEST_SKIP() << "this kernel does not report schedstat";
  EXPECT_GT(grew.load(), 5 * kNanosPerMilli) << "the waiter shared CPU 0 with a 30 ms spin";
}

}  // namespace
}  // namespace rac::rt
