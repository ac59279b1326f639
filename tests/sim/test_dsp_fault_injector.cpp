// cellsim's SENSOR command: run-time JR3 faults acting on the DSP emulator, timed in its
// 8 kHz samples, and bad arguments refused with the reason.
#include <gtest/gtest.h>

#include <vector>

#include "io/jr3/data_area.hpp"
#include "io/jr3/dsp_emulator.hpp"
#include "io/sim/dsp_fault_injector.hpp"
#include "io/sim/simulated_cell.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::sim {
namespace {

using jr3::offset::count;
using jr3::offset::filter;
using jr3::offset::kCountX;
using jr3::offset::kErrors;
using jr3::offset::kWarnings;

// The DSP of cellsim on a buffer, stepped as cell_process.cpp steps it.
struct Dsp {
  std::vector<std::uint32_t> words = std::vector<std::uint32_t>(jr3::kDataAreaWords);
  jr3::DataArea area{words.data()};
  jr3::DspEmulator dsp{area};
  DspFaultInjector faults;
  jr3::Wrench raw = jr3::Wrench::Zero();

  void samples(int n) {
    for (int i = 0; i < n; ++i) {
      faults.before_sample(dsp);
      dsp.step(raw);
    }
  }
  std::string say(const std::string& args) { return faults.command(args).at(0); }
  std::uint16_t word(std::uint32_t at) const { return area.load(at); }
  // filter[0] (decoupled, unfiltered) of `axis` in lb / lb·in (full scale 25, 25, 50, ...).
  double unfiltered(int axis) const {
    return jr3::counts_to_units(area.load_signed(filter(0) + static_cast<std::uint32_t>(axis)),
                                dsp.full_scale()[static_cast<std::size_t>(axis)]);
  }
};

TEST(SensorCommand, FreezeStopsEveryCounterForThatLongInSensorTime) {
  Dsp d;
  d.samples(10);
  EXPECT_EQ(d.say("FREEZE 10"), "Sensor frozen for 10.000 ms");
  const auto count_x = d.word(kCountX);
  const auto count1 = d.word(count(1));
  d.samples(80);  // 10 ms at 8 kHz: nothing moves, count_x included (the host sees it stale)
  EXPECT_EQ(d.word(kCountX), count_x);
  EXPECT_EQ(d.word(count(1)), count1);
  d.samples(1);  // then the DSP goes on where it stopped
  EXPECT_EQ(d.word(kCountX), static_cast<std::uint16_t>(count_x + 1));
  EXPECT_EQ(d.word(count(1)), static_cast<std::uint16_t>(count1 + 1));
}

TEST(SensorCommand, FreezeWithoutADurationLastsUntilClear) {
  Dsp d;
  d.samples(2);
  EXPECT_EQ(d.say("freeze"), "Sensor frozen until SENSOR CLEAR");
  const auto count_x = d.word(kCountX);
  d.samples(8000);
  EXPECT_EQ(d.word(kCountX), count_x);
  EXPECT_EQ(d.say("CLEAR"), "Sensor faults cleared");
  d.samples(1);
  EXPECT_NE(d.word(kCountX), count_x);
}

TEST(SensorCommand, SaturateSetsTheChannelsErrorBitAndClipsItsDataForItsTime) {
  Dsp d;
  d.raw[2] = 3.0;
  d.samples(4);
  EXPECT_EQ(d.word(kErrors), 0);
  EXPECT_EQ(d.say("SATURATE fz 5"), "Sensor fz saturated for 5.000 ms");
  d.samples(1);
  EXPECT_EQ(d.word(kErrors), jr3::error::kSatFx << 2);  // fz saturated, as the real JR3 says
  EXPECT_EQ(d.word(kWarnings) & (jr3::warning::kNearSatFx << 2), jr3::warning::kNearSatFx << 2);
  EXPECT_GT(d.unfiltered(2), 90.0);  // the ADC rail: about two default full scales (2 x 50 lb)
  EXPECT_NEAR(d.unfiltered(0), 0.0, 1e-9);  // the other channels read as before
  d.samples(39);                            // 40 samples = 5 ms in all
  EXPECT_EQ(d.word(kErrors), jr3::error::kSatFx << 2);
  d.samples(1);
  EXPECT_EQ(d.word(kErrors), 0);
  EXPECT_NEAR(d.unfiltered(2), 3.0, 0.01);
}

TEST(SensorCommand, SaturateWithoutADurationHoldsUntilClear) {
  Dsp d;
  EXPECT_EQ(d.say("SATURATE MX"), "Sensor mx saturated until SENSOR CLEAR");
  d.samples(8000);
  EXPECT_EQ(d.word(kErrors), jr3::error::kSatFx << 3);
  (void)d.say("CLEAR");
  d.samples(1);
  EXPECT_EQ(d.word(kErrors), 0);
}

TEST(SensorCommand, DriftMovesTheOffsetInOneSampleAndStays) {
  Dsp d;
  d.raw[2] = -1.2;  // the load's weight
  d.samples(4);
  EXPECT_EQ(d.say("DRIFT 2"), "Sensor offset drifts 2.000 on fz");
  d.samples(1);
  EXPECT_NEAR(d.unfiltered(2), 0.8, 0.01);
  d.samples(8000);  // a step, not a ramp: it stays where it went
  EXPECT_NEAR(d.unfiltered(2), 0.8, 0.01);
  EXPECT_EQ(d.say("DRIFT -0.5 fx"), "Sensor offset drifts -0.500 on fx");
  d.samples(1);
  EXPECT_NEAR(d.unfiltered(0), -0.5, 0.01);
  EXPECT_NEAR(d.unfiltered(2), 0.8, 0.01);
  (void)d.say("CLEAR");  // CLEAR removes the drift too
  d.samples(1);
  EXPECT_NEAR(d.unfiltered(0), 0.0, 0.01);
  EXPECT_NEAR(d.unfiltered(2), -1.2, 0.01);
}

TEST(SensorCommand, ADriftAskedWhileFrozenArrivesWithTheFirstProcessedSample) {
  Dsp d;
  (void)d.say("FREEZE 1");
  d.samples(2);
  (void)d.say("DRIFT 1.5");
  d.samples(6);  // still frozen: nothing processed, the drift waits
  EXPECT_NEAR(d.unfiltered(2), 0.0, 0.01);
  d.samples(1);
  EXPECT_NEAR(d.unfiltered(2), 1.5, 0.01);
}

TEST(SensorCommand, BadArgumentsAreRefusedWithTheReasonAndChangeNothing) {
  Dsp d;
  const auto refused = [&](const std::string& args, const std::string& why) {
    const std::string reply = d.say(args);
    EXPECT_EQ(reply.rfind("*Invalid argument* ", 0), 0u) << args << ": " << reply;
    EXPECT_NE(reply.find(why), std::string::npos) << args << ": " << reply;
  };
  refused("", "SENSOR needs a fault");
  refused("WARP 3", "unknown sensor fault 'WARP'");
  refused("FREEZE abc", "duration 'abc' must be milliseconds");
  refused("FREEZE -5", "duration '-5' must be milliseconds, 0 < ms <= 60000");
  refused("FREEZE 0", "0 < ms");
  refused("FREEZE 1e9", "0 < ms <= 60000");
  refused("FREEZE 10 20", "unexpected '20' after freeze");
  refused("SATURATE", "saturate needs an axis");
  refused("SATURATE qx", "axis 'qx' is not one of fx fy fz mx my mz");
  refused("SATURATE fz forever", "duration 'forever'");
  refused("DRIFT", "drift needs an amount");
  refused("DRIFT 30", "drift '30' must be a number, |lb| <= 25");
  refused("DRIFT nan", "drift 'nan'");
  refused("DRIFT 1 fw", "axis 'fw'");
  refused("CLEAR now", "unexpected 'now' after clear");
  EXPECT_NE(d.say("FREEZE x").find("SENSOR FREEZE [ms] | SENSOR SATURATE <axis> [ms]"),
            std::string::npos);  // the usage comes with every refusal
  const auto count_x = d.word(kCountX);
  d.samples(3);
  EXPECT_EQ(d.word(kCountX), static_cast<std::uint16_t>(count_x + 3));
  EXPECT_EQ(d.word(kErrors), 0);
}

TEST(SensorCommand, ApplyingFaultsBetweenSamplesAllocatesNothing) {
  Dsp d;
  (void)d.say("SATURATE fy 1");
  (void)d.say("DRIFT 1");
  (void)d.say("FREEZE 2");
  rac::test::AllocationScope scope;
  d.samples(100);
  EXPECT_EQ(scope.count(), 0u);
}

TEST(SensorCommand, TheSimulatedCellServesItOnTheSupervisorLineEvenDuringAlter) {
  SimulatedCell cell(rac::test::source_dir() / "config", "circular-chamfered", CellConfig{}, 1);
  auto r = cell.command("SENSOR", "FREEZE 200", true);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->front(), "Sensor frozen for 200.000 ms");
  r = cell.command("SENSOR", "SATURATE wz", false);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->front().rfind("*Invalid argument* axis 'wz'", 0), 0u) << r->front();
  // The request went to the cell's own injector, for the DSP thread.
  Dsp d;
  cell.dsp_faults().before_sample(d.dsp);
  const auto count_x = d.word(kCountX);
  d.dsp.step(jr3::Wrench::Zero());
  EXPECT_EQ(d.word(kCountX), count_x);
}

}  // namespace
}  // namespace rac::sim
