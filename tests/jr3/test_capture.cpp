// The NNC's steady-state capture on the lock-step clock: the master thread runs one DSP sample
// and one sampler cycle per tick while the test thread (the "NNC worker") captures.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "io/jr3/dsp_emulator.hpp"
#include "rt/cell/sampler/steady_state_capture.hpp"
#include "tests/jr3/lock_step.hpp"

namespace {
using namespace rac::jr3;
using namespace rac::cell;
using rac::rt::kNanosPerMilli;

class CaptureOnLockStep : public ::testing::Test {
 protected:
  CaptureOnLockStep()
      : dsp_(DataArea(words_.data())),
        sampler_(DataArea(words_.data()), SamplerConfig{}),
        lock_([this](rac::rt::Nanos now) {
          dsp_.step(raw_ + ringing(now));
          if (now < sampler_stops_at_) (void)sampler_.step(now);
        }) {}
  // The arm's lowest mode after a move, as the simulated cell rings (io/sim/sensor_physics):
  // 10 Hz, damping 0.22, on every force channel, from ring_start_ with ring_lb_ at its peak.
  Wrench ringing(rac::rt::Nanos now) const {
    if (ring_lb_ == 0 || now < ring_start_) return Wrench::Zero();
    const double t = static_cast<double>(now - ring_start_) * 1e-9;
    const double w = 2 * std::numbers::pi * 10.0;
    const double zeta = 0.22;
    const double r =
        ring_lb_ * std::exp(-zeta * w * t) * std::cos(w * std::sqrt(1 - zeta * zeta) * t);
    Wrench out = Wrench::Zero();
    out.head<3>().setConstant(r);
    return out;
  }
  void SetUp() override {
    registration_.emplace(lock_.clock().register_thread());
    ASSERT_TRUE(lock_.start(1));
  }
  void TearDown() override {
    registration_.reset();
    lock_.stop();
  }
  std::vector<std::uint32_t> words_ = std::vector<std::uint32_t>(kDataAreaWords);
  DspEmulator dsp_;
  Sampler sampler_;
  Wrench raw_ = Wrench::Zero();  // written by the test thread only while the master waits
  double ring_lb_ = 0;           // likewise
  rac::rt::Nanos ring_start_ = 0;
  // From this clock time on the sampler runs no cycle (its thread stalled): the capture feed
  // gets nothing more while the DSP goes on. Likewise written only while the master waits.
  rac::rt::Nanos sampler_stops_at_ = std::numeric_limits<rac::rt::Nanos>::max();
  rac::test::LockStep lock_;
  std::optional<rac::rt::SimClock::Registration> registration_;
};

TEST_F(CaptureOnLockStep, FixedModeWaitsTheSettleTimeThenAveragesTheWindow) {
  raw_ << 2, -1, 6, 0.5, 0, -0.5;
  ASSERT_TRUE(lock_.wait_ticks(10));
  CaptureConfig config;  // 500 ms settle, 400-sample window
  SteadyStateCapture capture(sampler_, lock_.clock(), config);
  const SpatialPattern p = capture.capture();
  EXPECT_EQ(p.end, SpatialPattern::End::kSettled);
  EXPECT_TRUE(p.steady);
  EXPECT_EQ(p.samples, 400u);
  EXPECT_LT((p.mean - raw_).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT(p.max_spread, 0.01);
  EXPECT_GE(p.waited, 550 * kNanosPerMilli);                    // settle + 50 ms window
  EXPECT_LE(p.waited, 550 * kNanosPerMilli + 2 * config.poll);  // no longer than needed
}

TEST_F(CaptureOnLockStep, AdaptiveModeEndsAsSoonAsTheReadingIsSteady) {
  raw_ << 2, -1, 6, 0.5, 0, -0.5;
  ASSERT_TRUE(lock_.wait_ticks(4000));  // settled already
  CaptureConfig config;
  config.adaptive = true;
  SteadyStateCapture capture(sampler_, lock_.clock(), config);
  const SpatialPattern p = capture.capture();
  EXPECT_EQ(p.end, SpatialPattern::End::kAdaptive);
  EXPECT_TRUE(p.steady);
  EXPECT_GE(p.waited, 100 * kNanosPerMilli);                    // one 800-sample span
  EXPECT_LE(p.waited, 100 * kNanosPerMilli + 2 * config.poll);  // and no longer
  EXPECT_LT((p.mean - raw_).cwiseAbs().maxCoeff(), 0.01);
}

// A look as short as the window can sit on a crest of the ringing, where the spread is small
// and the mean still a ring's amplitude away; the span covers a whole period of the mode.
TEST_F(CaptureOnLockStep, AdaptiveModeWaitsOutTheRingingBeforeItReads) {
  raw_ << 2, -1, 6, 0.5, 0, -0.5;
  ASSERT_TRUE(lock_.wait_ticks(4000));
  CaptureConfig config;
  config.adaptive = true;
  SteadyStateCapture capture(sampler_, lock_.clock(), config);
  for (const rac::rt::Nanos phase_ms : {0, 13, 27, 41}) {  // the move ends anywhere in a ring
    ring_start_ = lock_.clock().now() - phase_ms * kNanosPerMilli;
    ring_lb_ = 2.0;  // a contact's step overshoot
    const SpatialPattern p = capture.capture();
    ring_lb_ = 0;
    EXPECT_EQ(p.end, SpatialPattern::End::kAdaptive) << phase_ms;
    EXPECT_LT((p.mean - raw_).cwiseAbs().maxCoeff(), config.steady_spread)
        << "phase " << phase_ms << " ms: read after " << rac::rt::to_millis(p.waited) << " ms";
    EXPECT_LT(p.waited, 500 * kNanosPerMilli) << phase_ms;  // still shorter than the fixed wait
  }
}

TEST_F(CaptureOnLockStep, NoisyReadingIsReportedNotSteadyWithItsSpread) {
  Wrench sigma = Wrench::Constant(3.0);
  dsp_.faults().set_noise(sigma);
  ASSERT_TRUE(lock_.wait_ticks(10));
  CaptureConfig config;
  config.adaptive = true;
  SteadyStateCapture capture(sampler_, lock_.clock(), config);
  const SpatialPattern p = capture.capture();
  EXPECT_EQ(p.end, SpatialPattern::End::kSettled);  // never steady: waited the full settle
  EXPECT_FALSE(p.steady);
  EXPECT_GT(p.max_spread, config.steady_spread);
}

// A frozen DSP still gives the sampler a sample every cycle, flagged stale: the window fills
// at settle + window like any other and the reading is refused as not steady, with the flag.
TEST_F(CaptureOnLockStep, StaleSensorFillsTheWindowFlaggedAndNotSteady) {
  dsp_.set_frozen(true);
  ASSERT_TRUE(lock_.wait_ticks(10));
  CaptureConfig config;
  config.max_wait = 800 * kNanosPerMilli;
  SteadyStateCapture capture(sampler_, lock_.clock(), config);
  const SpatialPattern p = capture.capture();
  EXPECT_EQ(p.end, SpatialPattern::End::kSettled);
  EXPECT_EQ(p.samples, 400u);
  EXPECT_FALSE(p.steady);
  EXPECT_TRUE((p.flags & sample_flag::kStale) != 0);
  EXPECT_LT(p.waited, config.max_wait);
}

// No sample at all (the sampler stopped cycling): the wait ends at max_wait on the clock,
// not before and not a poll later, with an empty window and steady = false.
TEST_F(CaptureOnLockStep, NoSampleAtAllTimesOutAtMaxWait) {
  raw_ << 2, -1, 6, 0.5, 0, -0.5;
  ASSERT_TRUE(lock_.wait_ticks(10));
  sampler_stops_at_ = lock_.clock().now();
  CaptureConfig config;
  config.max_wait = 800 * kNanosPerMilli;
  SteadyStateCapture capture(sampler_, lock_.clock(), config);
  const rac::rt::Nanos called = lock_.clock().now();
  const SpatialPattern p = capture.capture();
  EXPECT_EQ(p.end, SpatialPattern::End::kTimeout);
  EXPECT_FALSE(p.steady);
  EXPECT_EQ(p.samples, 0u);
  EXPECT_GE(p.waited, config.max_wait);
  EXPECT_LE(p.waited, config.max_wait + config.poll);
  EXPECT_EQ(lock_.clock().now() - called, p.waited) << "waited on the lock-step clock";
}

// The sampler stops halfway through the window (25 ms of its 50, counted from the settle time
// in fixed mode, from the start in adaptive mode, which takes every sample): the capture does
// not end on the partial window, nor hang; it times out at max_wait with the samples it had,
// not steady although they are clean.
TEST_F(CaptureOnLockStep, APartialWindowTimesOutAtMaxWaitWithWhatItHad) {
  raw_ << 2, -1, 6, 0.5, 0, -0.5;
  ASSERT_TRUE(lock_.wait_ticks(10));
  for (const bool adaptive : {false, true}) {
    CaptureConfig config;
    config.adaptive = adaptive;
    config.max_wait = 800 * kNanosPerMilli;
    SteadyStateCapture capture(sampler_, lock_.clock(), config);
    sampler_stops_at_ = lock_.clock().now() + (adaptive ? 0 : config.settle) + 25 * kNanosPerMilli;
    const SpatialPattern p = capture.capture();
    sampler_stops_at_ = std::numeric_limits<rac::rt::Nanos>::max();
    EXPECT_EQ(p.end, SpatialPattern::End::kTimeout) << adaptive;
    EXPECT_FALSE(p.steady) << adaptive;
    EXPECT_GE(p.waited, config.max_wait) << adaptive;
    EXPECT_LE(p.waited, config.max_wait + config.poll) << adaptive;
    EXPECT_GE(p.samples, 199u) << adaptive;  // 25 ms at 8 kHz
    EXPECT_LE(p.samples, 201u) << adaptive;
    EXPECT_LT(p.max_spread, 0.01) << adaptive;
    EXPECT_LT((p.mean - raw_).cwiseAbs().maxCoeff(), 0.01) << adaptive;
  }
}

TEST(CaptureConfig, SettleBelowTheBudgetNeedsAdaptiveMode) {
  CaptureConfig c;
  c.settle = 200 * kNanosPerMilli;
  EXPECT_THROW(c.validate(), SamplerConfigError);
  c.adaptive = true;
  EXPECT_NO_THROW(c.validate());
  c.window = 1;
  EXPECT_THROW(c.validate(), SamplerConfigError);
  c.window = 400;
  c.steady_span = 399;  // the span must hold the window
  EXPECT_THROW(c.validate(), SamplerConfigError);
}

}  // namespace
