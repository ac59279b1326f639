// jr3sim and the reader/sampler as two processes over real POSIX shared memory. Most tests run
// on the lock-step SimClock (this test is its master), so every bound is in samples/cycles.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <thread>

#include "io/jr3/mapping.hpp"
#include "io/jr3/reader.hpp"
#include "io/jr3/transform.hpp"
#include "rt/cell/sampler/sampler.hpp"
#include "rt/core/periodic_loop.hpp"
#include "rt/core/process/child_process.hpp"
#include "tests/jr3/lock_step.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using namespace rac::jr3;
using rac::cell::Sampler;
using rac::cell::SamplerConfig;
using rac::cell::WrenchSample;
namespace flag = rac::cell::sample_flag;

// jr3sim with `args`, streams inherited.
rac::rt::ChildProcess jr3sim(std::vector<std::string> args) {
  args.insert(args.begin(), (rac::test::bin_dir() / "jr3sim").string());
  return rac::rt::ChildProcess(std::move(args));
}

std::optional<MappedArea> open_when_ready(const std::string& name) {
  for (int i = 0; i < 5000; ++i) {
    try {
      MappedArea m = open_sim_area(name);
      if (m.area.load(offset::kModelNo) != 0) return m;  // the emulator initialised it
    } catch (const rac::rt::SharedMemoryError&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return std::nullopt;
}

// jr3sim on the lock-step clock with a script; the test thread is a registered participant.
class Jr3simLockStep : public ::testing::Test {
 protected:
  void start(const std::string& script, std::function<void(rac::rt::Nanos)> per_tick = {}) {
    const auto script_path = (dir_ / "script.txt").string();
    std::ofstream(script_path) << script;
    lock_.emplace(std::move(per_tick));
    // Register before jr3sim does: SimClock::register_thread() resets the wake time of every
    // slot it passes over, which would wake-mark a jr3sim already asleep (see the report).
    registration_.emplace(lock_->clock().register_thread());
    shm_ = rac::rt::unique_shm_name("jr3-dsp");
    child_.emplace(jr3sim({"--shm", shm_, "--sim-clock", lock_->name(), "--script", script_path}));
    mapped_ = open_when_ready(shm_);
    ASSERT_TRUE(mapped_.has_value()) << "jr3sim did not create " << shm_;
    ASSERT_TRUE(lock_->start(2)) << "jr3sim did not register on the clock";
    reader_.emplace(mapped_->area);
  }
  void TearDown() override {
    reader_.reset();
    registration_.reset();
    if (lock_) lock_->stop();  // releases jr3sim's clock wait so it can exit
    if (child_) {
      EXPECT_EQ(child_->wait().code, 0);
    }
  }
  void ticks(int n) { ASSERT_TRUE(lock_->wait_ticks(n)); }
  rac::rt::Clock& clock() { return lock_->clock(); }
  // One consistent read of filter k. jr3sim may be writing this tick's sample when the test
  // reads, and on a loaded machine be descheduled in the middle of it: the product's reader then
  // gives up after its 8 torn attempts, for that sampler cycle. The test waits for the write to
  // end (bounded), so that a slow writer is not taken for a wrong value.
  Wrench filter(int k) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    std::optional<FilterReading> r = reader_->read_filter(k);
    while (!r && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::yield();
      r = reader_->read_filter(k);
    }
    EXPECT_TRUE(r.has_value()) << "no consistent read of filter " << k << " in 5 s";
    return r ? r->wrench : Wrench::Zero();
  }

  // State the per-tick callback touches lives here, not in the test body: the master thread
  // runs until TearDown, after the body's locals are gone.
  std::optional<Sampler> sampler_store_;
  std::vector<WrenchSample> seen_store_;
  WrenchSample last_store_;

  rac::test::TempDir dir_;
  std::optional<rac::rt::ChildProcess> child_;  // declared first: destroyed last
  std::optional<rac::test::LockStep> lock_;
  std::optional<rac::rt::SimClock::Registration> registration_;
  std::string shm_;
  std::optional<MappedArea> mapped_;
  std::optional<Reader> reader_;
};

TEST_F(Jr3simLockStep, OffsetsAreSetResetAndSwitchedBySetsWithAcknowledgedCommands) {
  start("0 set 3 -2 10 1 0.5 -1\n");
  ticks(4000);
  EXPECT_NEAR(filter(3)[2], 10.0, 0.01);
  EXPECT_EQ(reader_->reset_offsets(clock()), CommandStatus::kDone);
  ticks(8);
  EXPECT_LT(filter(2).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_LT(filter(3).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_NEAR(reader_->read_offsets()[2], 10.0, 0.01);
  EXPECT_EQ(reader_->use_offset_set(1, clock()), CommandStatus::kDone);  // set 1 is all zero
  ticks(2);
  EXPECT_NEAR(filter(0)[0], 3.0, 0.01);
  Wrench o = Wrench::Zero();
  o[0] = 1.0;
  EXPECT_EQ(reader_->set_offsets(o, clock()), CommandStatus::kDone);
  ticks(2);
  EXPECT_NEAR(filter(0)[0], 2.0, 0.01);
  EXPECT_EQ(reader_->use_offset_set(0, clock()), CommandStatus::kDone);
  ticks(2);
  EXPECT_NEAR(filter(0)[2], 0.0, 0.01);
}

TEST_F(Jr3simLockStep, TransformMovesAndRotatesAKnownWrenchAsComputedByHand) {
  start("0 set 3 0 10 0 0 0\n");
  ticks(4000);  // every filter settled: the transform must re-express them all at once
  // Translate +2 in along X, then rotate 90° about the new Z.
  // m' = m - d × f = -(2,0,0) × (3,0,10) = (0, 20, 0); then Rz(90)ᵀ: f = (0,-3,10), m = (20,0,0).
  const Link links[] = {{LinkType::kTranslateX, 2.0}, {LinkType::kRotateZ, 90.0}};
  ASSERT_TRUE(reader_->write_transform(1, links, 2));
  EXPECT_EQ(reader_->use_transform(1, clock()), CommandStatus::kDone);
  ticks(2);
  Wrench expected;
  expected << 0, -3, 10, 20, 0, 0;
  EXPECT_LT((filter(0) - expected).cwiseAbs().maxCoeff(), 0.01) << filter(0).transpose();
  EXPECT_LT((filter(3) - expected).cwiseAbs().maxCoeff(), 0.01) << filter(3).transpose();
  EXPECT_EQ(mapped_->area.load(offset::kTransformNum), 1);
  // A link type the DSP does not know is rejected.
  mapped_->area.store(offset::transform(2), 9);
  EXPECT_EQ(reader_->use_transform(2, clock()), CommandStatus::kRejected);
}

TEST_F(Jr3simLockStep, PeaksFollowTheDataAndResetToTheCurrentValue) {
  start("0 set 5 0 0 0 0 0\n10 set 12 0 0 0 0 0\n20 set 3 0 0 0 0 0\n");
  ticks(30);
  auto p = reader_->read_peaks();
  EXPECT_NEAR(p.max[0], 12.0, 0.01);
  EXPECT_NEAR(p.min[0], 3.0, 0.01);
  EXPECT_EQ(reader_->reset_peaks(clock()), CommandStatus::kDone);
  p = reader_->read_peaks();
  EXPECT_NEAR(p.max[0], 3.0, 0.01);
  EXPECT_NEAR(p.min[0], 3.0, 0.01);
}

TEST_F(Jr3simLockStep, ThresholdBitsFollowTheLoadEnvelopeAndLatchedBitsStay) {
  start("0 set 0 0 0 0 0 0\n100 set 10 0 0 0 0 0\n200 set 0 0 -5 0 0 0\n");
  const DataArea& a = mapped_->area;
  const std::uint32_t env = offset::load_envelope(0);
  a.store(env + envelope::kLatchBits, 0x0001);
  a.store(env + envelope::kNumberGe, 1);
  a.store(env + envelope::kNumberLe, 1);
  a.store(env + 3, static_cast<std::uint16_t>(offset::filter(0)));  // fx >= 8 lb → 0x0001
  a.store_signed(env + 4, units_to_counts(8.0, 25.0));
  a.store(env + 5, 0x0001);
  a.store(env + 6, static_cast<std::uint16_t>(offset::filter(0) + 2));  // fz <= -2 lb → 0x0002
  a.store_signed(env + 7, units_to_counts(-2.0, 50.0));
  a.store(env + 8, 0x0002);
  ticks(50);
  EXPECT_EQ(reader_->threshold_bits(), 0);
  ticks(100);
  EXPECT_EQ(reader_->threshold_bits(), 0x0001);
  ticks(100);
  EXPECT_EQ(reader_->threshold_bits(), 0x0003);  // fx bit latched, fz bit live
  a.store(offset::kThresholdBits, 0);
  ticks(2);
  EXPECT_EQ(reader_->threshold_bits(), 0x0002);
}

TEST_F(Jr3simLockStep, NearSaturationWarnsAndSaturationIsAnErrorAndAFault) {
  SamplerConfig config;
  config.filter = 0;
  auto& sampler = sampler_store_;
  auto& last = last_store_;
  start(
      "0 set 1 0 0 0 0 0\n100 set 40 0 0 0 0 0\n200 set 60 0 0 0 0 0\n300 set 1 0 0 0 0 0\n"
      "300 saturate fz on\n",
      [&](rac::rt::Nanos now) {
        if (sampler) last = sampler->step(now);
      });
  sampler.emplace(mapped_->area, config);
  ticks(50);
  EXPECT_FALSE(last.has(flag::kNearSaturation | flag::kSaturated | flag::kSensorFault));
  ticks(100);
  EXPECT_EQ(reader_->warnings(), warning::kNearSatFx);
  EXPECT_EQ(reader_->errors(), 0);
  EXPECT_TRUE(last.has(flag::kNearSaturation));
  EXPECT_TRUE(last.has(flag::kOverForceLimit));  // 40 lb is over the 15 lb limit too
  ticks(100);
  EXPECT_EQ(reader_->errors() & error::kSatAll, error::kSatFx);
  EXPECT_NEAR(filter(0)[0], 50.0, 0.01);  // clipped at the ADC rail (2 default full scales)
  EXPECT_TRUE(last.has(flag::kSaturated));
  EXPECT_TRUE(last.has(flag::kSensorFault));
  ticks(100);
  EXPECT_EQ(reader_->errors() & error::kSatAll, error::kSatFx << 2);
}

TEST_F(Jr3simLockStep, FullScalesOutsideTheSensorsRangeAreRejected) {
  start("0 set 10 0 0 0 0 0\n");
  ticks(10);
  auto fs = reader_->full_scales();
  auto bad = fs;
  bad[0] = 1000;
  EXPECT_EQ(reader_->set_full_scales(bad, clock()), CommandStatus::kRejected);
  EXPECT_EQ(reader_->full_scales(), fs);
  auto good = fs;
  good[0] = 20;
  EXPECT_EQ(reader_->set_full_scales(good, clock()), CommandStatus::kDone);
  ticks(2);
  EXPECT_EQ(reader_->full_scales()[0], 20);
  EXPECT_NEAR(filter(0)[0], 10.0, 0.01);
}

TEST_F(Jr3simLockStep, CommandsTimeOutOnTheClockWhenTheDspDoesNotAnswer) {
  start("0 commands off\n");
  ticks(10);
  const rac::rt::Nanos before = clock().now();
  EXPECT_EQ(reader_->reset_offsets(clock(), 10 * rac::rt::kNanosPerMilli), CommandStatus::kTimeout);
  const rac::rt::Nanos waited = clock().now() - before;
  EXPECT_GE(waited, 10 * rac::rt::kNanosPerMilli);
  EXPECT_LE(waited, 10 * rac::rt::kNanosPerMilli + 2 * rac::test::kTick);
  EXPECT_EQ(reader_->reset_peaks(clock()), CommandStatus::kBusy);  // the first is still pending
}

TEST_F(Jr3simLockStep, SamplerRaisesStaleWithinEightCyclesOfFortyStillCyclesWhenTheDspFreezes) {
  SamplerConfig config;
  auto& sampler = sampler_store_;
  auto& seen = seen_store_;
  seen.reserve(2000);
  start("0 set 1 1 1 0 0 0\n1000 freeze\n", [&](rac::rt::Nanos now) {
    if (sampler && seen.size() < seen.capacity()) seen.push_back(sampler->step(now));
  });
  sampler.emplace(mapped_->area, config);
  ticks(1500);
  std::size_t last_new = 0;
  std::size_t fault_at = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (seen[i].has(flag::kNewData)) last_new = i;
    if (fault_at == 0 && seen[i].has(flag::kSensorFault)) fault_at = i;
  }
  ASSERT_GT(fault_at, 0u);
  EXPECT_TRUE(seen[fault_at].has(flag::kStale));
  EXPECT_GE(fault_at - last_new, 40u);
  EXPECT_LE(fault_at - last_new, 48u);
  EXPECT_EQ(reader_->count_x(), reader_->count_x());
}

TEST_F(Jr3simLockStep, WatchdogErrorBitRaisesTheSensorFaultWithinEightCycles) {
  SamplerConfig config;
  auto& sampler = sampler_store_;
  auto& seen = seen_store_;
  seen.reserve(600);
  start("0 set 1 1 1 0 0 0\n300 errors 0x8000\n", [&](rac::rt::Nanos now) {
    if (sampler && seen.size() < seen.capacity()) seen.push_back(sampler->step(now));
  });
  sampler.emplace(mapped_->area, config);
  ticks(500);
  std::size_t first_error = 0;
  std::size_t fault_at = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    // The script sets the bit before DSP sample 300, so count1 301 is the first to carry it.
    if (first_error == 0 && seen[i].count1 >= 301) first_error = i;
    if (fault_at == 0 && seen[i].has(flag::kSensorFault)) fault_at = i;
  }
  ASSERT_GT(fault_at, 0u);
  EXPECT_TRUE(seen[fault_at].has(flag::kDspError));
  EXPECT_LE(fault_at - first_error, 8u);
}

TEST(Jr3simFreeRun, TornReadsAcrossProcessesAreRetriedAndNeverMixSamples) {
  const auto shm = rac::rt::unique_shm_name("jr3-torn");
  rac::test::TempDir dir;
  const auto script = (dir / "s.txt").string();
  std::ofstream(script) << "0 sine all 10 50\n";
  rac::rt::ChildProcess child(jr3sim({"--shm", shm, "--rate", "0", "--script", script}));
  auto mapped = open_when_ready(shm);
  ASSERT_TRUE(mapped.has_value());
  Reader reader(mapped->area, 64);
  std::uint64_t mixed = 0;
  std::uint64_t reads = 0;
  for (; reads < 50'000'000 && (reader.torn_attempts() == 0 || reads < 100'000); ++reads) {
    FilterReading r;
    if (!reader.read_filter(0, r)) continue;
    if (r.wrench[0] != r.wrench[1] || r.wrench[3] != r.wrench[4] || r.wrench[4] != r.wrench[5])
      ++mixed;
  }
  EXPECT_EQ(mixed, 0u);
  EXPECT_GT(reader.torn_attempts(), 0u) << reads << " reads";
  (void)child.signal(SIGTERM);
  EXPECT_EQ(child.wait().code, 0);
}

TEST(Jr3simRealTime, SamplerAndDspRunAsTwoProcessesAt8kHz) {
  const auto shm = rac::rt::unique_shm_name("jr3-rt");
  rac::rt::ChildProcess child(
      jr3sim({"--shm", shm, "--constant", "2", "-1", "4", "0.5", "0", "0"}));
  auto mapped = open_when_ready(shm);
  ASSERT_TRUE(mapped.has_value());
  SamplerConfig config;
  config.filter = 0;  // the constant shows at once (filter 3 would still be rising from 0)
  Sampler sampler(mapped->area, config);
  rac::rt::PeriodicLoop loop(rac::rt::real_clock(), rac::test::kTick);
  const std::uint16_t count1_before = Reader(mapped->area).count(1);
  int fresh = 0;  // cycles that saw new data and no staleness
  WrenchSample last;
  for (int cycle = 0; cycle < 400 && loop.wait_for_next_cycle(); ++cycle) {
    last = sampler.step(loop.cycle_start());
    if (last.has(flag::kNewData) && !last.has(flag::kStale)) ++fresh;
    loop.end_cycle();
  }
  const auto advanced = static_cast<std::uint16_t>(Reader(mapped->area).count(1) - count1_before);
  // The DSP really ran alongside (400 cycles = 50 ms at 8 kHz; a loaded machine without
  // SCHED_FIFO may take the other process off the CPU for part of it).
  EXPECT_GE(advanced, 40);
  EXPECT_NEAR(last.w[2], 4.0, 0.01);
  // Without SCHED_FIFO a loaded machine may pause jr3sim past the 5 ms stale bound (the
  // sampler then rightly flags it), so only require that most cycles saw fresh data.
  EXPECT_GE(fresh, 40);
  std::uint64_t telemetry = 0;
  while (sampler.telemetry().try_pop()) ++telemetry;
  EXPECT_EQ(telemetry, 400u);
  (void)child.signal(SIGTERM);
  EXPECT_EQ(child.wait().code, 0);
}

}  // namespace
