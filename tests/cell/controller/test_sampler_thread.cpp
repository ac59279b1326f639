// The sampler's one thread (SamplerThread, what the controller runs), paced in lock-step by a
// simulated clock: one cycle per tick, every cycle's sample in the telemetry ring, the safety
// table evaluated without a trip on a light load. (The trips themselves: test_safety_table.cpp.)
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "io/jr3/dsp_emulator.hpp"
#include "rt/cell/controller/sampler_thread.hpp"
#include "tests/jr3/lock_step.hpp"

namespace {
using namespace rac::jr3;
using namespace rac::cell;

constexpr double kRateHz = 8000.0;

TEST(SamplerThread, RunsOneCyclePerTickOfTheSimulatedClockAndFillsTheTelemetry) {
  std::vector<std::uint32_t> words(kDataAreaWords);
  DspEmulator dsp{DataArea(words.data())};
  Sampler sampler(DataArea(words.data()), SamplerConfig{});
  Safety safety;
  Wrench raw = Wrench::Constant(1.0);
  rac::test::LockStep lock([&](rac::rt::Nanos) { dsp.step(raw); });
  {
    const auto registration = lock.clock().register_thread();
    SamplerThread thread(sampler, lock.clock(), safety, nullptr, kRateHz);
    rac::rt::ThreadSetup setup;
    setup.name = "rac-sampler";
    setup.priority = 0;  // a test needs no SCHED_FIFO
    (void)thread.start(setup);
    ASSERT_TRUE(lock.start(2));
    ASSERT_TRUE(lock.wait_ticks(400));
    const auto cycles = sampler.cycles();
    EXPECT_GE(cycles, 398u);
    EXPECT_LE(cycles, 401u);
    ASSERT_NE(thread.loop(), nullptr);
    // The loop thread woke on the same tick as this one and may be finishing that cycle.
    const auto loop_cycles = static_cast<std::int64_t>(thread.loop()->cycles());
    EXPECT_LE(std::abs(loop_cycles - static_cast<std::int64_t>(cycles)), 1);
    EXPECT_FALSE(sampler.latest().read().has(sample_flag::kStale));
    EXPECT_TRUE(safety.motion_allowed()) << "1 lb on every axis is far inside the limits";
    lock.stop();  // the loop's sleep returns false once the clock shuts down
    thread.stop();
  }
  std::uint64_t telemetry = 0;
  while (sampler.telemetry().try_pop()) ++telemetry;
  EXPECT_EQ(telemetry, sampler.cycles());
}

}  // namespace
