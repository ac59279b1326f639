// The sampler's host-side work and limits, one cycle at a time against an in-process DSP.
#include <gtest/gtest.h>

#include <vector>

#include "io/jr3/dsp_emulator.hpp"
#include "io/jr3/transform.hpp"
#include "rt/cell/sampler/sampler.hpp"
#include "tests/support/alloc_counter.hpp"

namespace {
using namespace rac::jr3;
using namespace rac::cell;
namespace flag = sample_flag;

struct Bench {
  explicit Bench(const SamplerConfig& config)
      : dsp(DataArea(words.data())), sampler(DataArea(words.data()), config) {}
  // One DSP sample then one sampler cycle.
  const WrenchSample& cycle(const Wrench& raw) {
    dsp.step(raw);
    t += 125'000;
    return sampler.step(t);
  }
  std::vector<std::uint32_t> words = std::vector<std::uint32_t>(kDataAreaWords);
  DspEmulator dsp;
  Sampler sampler;
  rac::rt::Nanos t = 0;
};

Wrench axis(int i, double v) {
  Wrench w = Wrench::Zero();
  w[i] = v;
  return w;
}

SamplerConfig unfiltered() {
  SamplerConfig c;
  c.filter = 0;
  return c;
}

TEST(Sampler, ForceLimitLatchesInTheVeryCycleThatReadsItAndStaysUntilCleared) {
  Bench b(unfiltered());
  EXPECT_FALSE(b.cycle(axis(0, 14.9)).has(flag::kOverForceLimit));
  const auto& over = b.cycle(axis(0, 15.01));
  EXPECT_TRUE(over.has(flag::kOverForceLimit));
  EXPECT_TRUE(over.has(flag::kOverForceNow));
  const auto& after = b.cycle(axis(0, 1.0));
  EXPECT_TRUE(after.has(flag::kOverForceLimit));
  EXPECT_FALSE(after.has(flag::kOverForceNow));
  b.sampler.request_clear_latches();
  EXPECT_FALSE(b.cycle(axis(0, 1.0)).has(flag::kOverForceLimit));
}

TEST(Sampler, MomentLimitAndNegativeComponentsCountToo) {
  Bench b(unfiltered());
  EXPECT_FALSE(b.cycle(axis(5, -14.9)).has(flag::kOverForceLimit));
  EXPECT_TRUE(b.cycle(axis(5, -15.05)).has(flag::kOverForceLimit));
  Bench c(unfiltered());
  EXPECT_TRUE(c.cycle(axis(1, -15.05)).has(flag::kOverForceLimit));
}

TEST(Sampler, OnTheDefaultFilterTheFlagComesWithTheFirstFilteredSampleOverTheLimit) {
  Bench b(SamplerConfig{});
  for (int i = 0; i < 4000; ++i) {
    const auto& s = b.cycle(axis(2, 20.0));  // a step to 20 lb through the 31.25 Hz filter
    const bool over_now = std::abs(s.w[2]) >= 15.0;
    EXPECT_EQ(s.has(flag::kOverForceNow), over_now);
    if (over_now) {
      EXPECT_TRUE(s.has(flag::kOverForceLimit));
      return;
    }
    EXPECT_FALSE(s.has(flag::kOverForceLimit)) << "cycle " << i;
  }
  FAIL() << "the filtered step never reached the limit";
}

TEST(Sampler, TareRemovesTheBiasAndGravityCompensationTheToolWeight) {
  SamplerConfig config = unfiltered();
  config.gravity = axis(2, -2.0);  // the tool pulls 2 lb down the sensor's Z
  config.tare_samples = 10;
  Bench b(config);
  Wrench raw;
  raw << 1, 2, 3, 0.5, -0.5, 1;  // a free-space reading: sensor bias plus the tool weight
  b.cycle(raw);
  b.sampler.request_tare();
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(b.cycle(raw).has(flag::kTaring));
  EXPECT_EQ(b.sampler.tares_done(), 1u);
  EXPECT_LT((b.sampler.bias() - (raw - config.gravity)).cwiseAbs().maxCoeff(), 0.01);
  const auto& s = b.cycle(raw);
  EXPECT_FALSE(s.has(flag::kTaring));
  EXPECT_LT(s.wrench().cwiseAbs().maxCoeff(), 0.01);  // free space reads zero contact
  EXPECT_NEAR(b.cycle(raw + axis(0, 5.0)).w[0], 5.0, 0.01);
}

TEST(Sampler, SensorToToolTransformIsAppliedOnTheHost) {
  SamplerConfig config = unfiltered();
  // Tool tip 4 in below the sensor on Z: m_tool = m - p × f.
  config.sensor_to_tool = wrench_transform(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -4));
  Bench b(config);
  const auto& s = b.cycle(axis(0, 2.0));  // 2 lb along X
  // p × f = (0,0,-4) × (2,0,0) = (0, -8, 0) → m = (0, 8, 0)
  EXPECT_NEAR(s.w[0], 2.0, 0.01);
  EXPECT_NEAR(s.w[4], 8.0, 0.01);
}

TEST(Sampler, SaturationAndDspErrorsRaiseTheLatchedSensorFaultInTheSameCycle) {
  Bench b(unfiltered());
  EXPECT_FALSE(b.cycle(axis(0, 1)).has(flag::kSensorFault));
  b.dsp.faults().set_saturated(3, true);
  const auto& s = b.cycle(axis(0, 1));
  EXPECT_TRUE(s.has(flag::kSaturated));
  EXPECT_TRUE(s.has(flag::kSensorFault));
  b.dsp.faults().set_saturated(3, false);
  const auto& later = b.cycle(axis(0, 1));
  EXPECT_FALSE(later.has(flag::kSaturated));
  EXPECT_TRUE(later.has(flag::kSensorFault));  // latched
  b.sampler.request_clear_latches();
  EXPECT_FALSE(b.cycle(axis(0, 1)).has(flag::kSensorFault));
  b.dsp.set_injected_errors(error::kCalibrationCrc);
  EXPECT_TRUE(b.cycle(axis(0, 1)).has(flag::kDspError | flag::kSensorFault));
  b.dsp.set_injected_errors(error::kBusy);  // busy is not a fault
  b.sampler.request_clear_latches();
  EXPECT_FALSE(b.cycle(axis(0, 1)).has(flag::kDspError | flag::kSensorFault));
}

TEST(Sampler, ASaturatedChannelIsASensorFaultNotAForceLimit) {
  // fz held at the ADC rail reads ~2 full scales (100 lb): that number is not a force, and
  // the report must name the saturation, not the force limit.
  Bench b(unfiltered());
  b.dsp.faults().set_saturated(2, true);
  const auto& s = b.cycle(axis(2, 1));
  EXPECT_TRUE(s.has(flag::kSaturated));
  EXPECT_TRUE(s.has(flag::kSensorFault));
  EXPECT_TRUE(s.has(flag::kOverForceNow));  // where the reading is, for the operator's reset
  EXPECT_FALSE(s.has(flag::kOverForceLimit));
  b.dsp.faults().set_saturated(2, false);
  // While the fault is latched, what the filters still carry does not add a second cause...
  EXPECT_FALSE(b.cycle(axis(2, 20)).has(flag::kOverForceLimit));
  // ...and once the operator acknowledged it, a real over-force trips at once again.
  b.sampler.request_clear_latches();
  const auto& after = b.cycle(axis(2, 20));
  EXPECT_FALSE(after.has(flag::kSensorFault));
  EXPECT_TRUE(after.has(flag::kOverForceLimit));
}

TEST(Sampler, SlowDspIsStaleOnlyWhenItStallsLongerThanTheBound) {
  SamplerConfig config;
  config.stale_cycles = 40;
  Bench b(config);
  b.dsp.set_slow_down(30);  // a sample every 30 cycles: fresh enough
  for (int i = 0; i < 300; ++i) EXPECT_FALSE(b.cycle(Wrench::Zero()).has(flag::kStale)) << i;
  b.dsp.set_slow_down(60);  // every 60 cycles: stale for 20 of every 60
  int stale = 0;
  for (int i = 0; i < 600; ++i) stale += b.cycle(Wrench::Zero()).has(flag::kStale) ? 1 : 0;
  EXPECT_GE(stale, 180);
  EXPECT_LE(stale, 220);
}

TEST(Sampler, EverySampleGoesToTelemetryAndTheNewestToTheMailbox) {
  Bench b(unfiltered());
  for (int i = 0; i < 100; ++i) b.cycle(axis(0, i * 0.1));
  std::uint64_t n = 0;
  while (auto s = b.sampler.telemetry().try_pop()) EXPECT_EQ(s->seq, n++);
  EXPECT_EQ(n, 100u);
  const auto& latest = b.sampler.latest().read();
  EXPECT_EQ(latest.seq, 99u);
  EXPECT_NEAR(latest.w[0], 9.9, 0.01);
}

TEST(Sampler, BadConfigValuesAreRejectedByName) {
  SamplerConfig c;
  c.filter = 7;
  std::vector<std::uint32_t> words(kDataAreaWords);
  try {
    Sampler s(DataArea(words.data()), c);
    FAIL();
  } catch (const SamplerConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("filter"), std::string::npos);
  }
  c = SamplerConfig{};
  c.force_limit_lb = -1;
  EXPECT_THROW(Sampler(DataArea(words.data()), c), SamplerConfigError);
}

TEST(SamplerNoAlloc, CycleAllocatesNothingAfterStartUp) {
  SamplerConfig config;
  Bench b(config);
  b.sampler.arm_capture(true);
  b.cycle(Wrench::Zero());
  b.sampler.request_tare();
  const rac::test::AllocationScope scope;
  for (int i = 0; i < 20000; ++i) {
    b.dsp.step(axis(0, (i % 100) * 0.2));  // crosses the force limit, fills and drains rings
    b.t += 125'000;
    (void)b.sampler.step(b.t);
    if (i % 8 == 0) {
      while (b.sampler.telemetry().try_pop()) {
      }
    }
    (void)b.sampler.latest().read();
    if (i == 10000) b.sampler.request_clear_latches();
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_GT(b.sampler.capture_feed().drops(), 0u);  // the feed filled up and dropped, no growth
}

}  // namespace
