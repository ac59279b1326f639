// The sampler's own thread, paced in lock-step by a simulated clock: one cycle per tick.
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "io/jr3/dsp_emulator.hpp"
#include "rt/cell/sampler/sampler_loop.hpp"
#include "tests/jr3/lock_step.hpp"

namespace {
using namespace rac::jr3;
using namespace rac::cell;

TEST(SamplerLoop, RunsOneCyclePerTickOfTheSimulatedClock) {
  std::vector<std::uint32_t> words(kDataAreaWords);
  DspEmulator dsp{DataArea(words.data())};
  Sampler sampler(DataArea(words.data()), SamplerConfig{});
  Wrench raw = Wrench::Constant(1.0);
  rac::test::LockStep lock([&](rac::rt::Nanos) { dsp.step(raw); });
  {
    const auto registration = lock.clock().register_thread();
    SamplerLoop loop;
    SamplerLoopSetup setup;
    setup.thread.priority = 0;  // a test needs no SCHED_FIFO
    loop.start(sampler, lock.clock(), setup);
    ASSERT_TRUE(lock.start(2));
    ASSERT_TRUE(lock.wait_ticks(400));
    const auto cycles = sampler.cycles();
    EXPECT_GE(cycles, 398u);
    EXPECT_LE(cycles, 401u);
    ASSERT_NE(loop.loop(), nullptr);
    // The loop thread woke on the same tick as this one and may be finishing that cycle.
    const auto loop_cycles = static_cast<std::int64_t>(loop.loop()->cycles());
    EXPECT_LE(std::abs(loop_cycles - static_cast<std::int64_t>(cycles)), 1);
    EXPECT_FALSE(sampler.latest().read().has(sample_flag::kStale));
    lock.stop();  // the loop's sleep returns false once the clock shuts down
    loop.stop();
  }
  std::uint64_t telemetry = 0;
  while (sampler.telemetry().try_pop()) ++telemetry;
  EXPECT_EQ(telemetry, sampler.cycles());
}

}  // namespace
