// The DSP emulator's own features, one sample at a time on memory the test owns: counters,
// vector magnitudes, rate data, slow-down, freeze, the raw-input faults and the script format.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "io/jr3/dsp_emulator.hpp"
#include "io/jr3/dsp_script.hpp"
#include "io/jr3/reader.hpp"

namespace {
using namespace rac::jr3;

struct Dsp {
  std::vector<std::uint32_t> words = std::vector<std::uint32_t>(kDataAreaWords);
  DataArea area{words.data()};
  DspEmulator dsp{area};
  Reader reader{area};
  void run(int n, const Wrench& raw) {
    for (int i = 0; i < n; ++i) dsp.step(raw);
  }
};

Wrench wrench(double fx, double fy, double fz, double mx, double my, double mz) {
  Wrench w;
  w << fx, fy, fz, mx, my, mz;
  return w;
}

TEST(DspEmulator, CountersRunAtTheirStagesRatesAndCountXEveryPass) {
  Dsp d;
  d.run(4096, Wrench::Zero());
  EXPECT_EQ(d.reader.count(1), 4096);
  EXPECT_EQ(d.reader.count(2), 1024);
  EXPECT_EQ(d.reader.count(3), 256);
  EXPECT_EQ(d.reader.count(6), 4);
  EXPECT_EQ(d.reader.count_x(), 4096);
}

TEST(DspEmulator, FreezeStopsEverythingAndSlowDownOnlyTheData) {
  Dsp d;
  d.run(10, Wrench::Zero());
  d.dsp.set_frozen(true);
  d.run(10, Wrench::Zero());
  EXPECT_EQ(d.reader.count(1), 10);
  EXPECT_EQ(d.reader.count_x(), 10);
  d.dsp.set_frozen(false);
  d.dsp.set_slow_down(5);
  d.run(100, Wrench::Zero());
  EXPECT_EQ(d.reader.count(1), 30);
  EXPECT_EQ(d.reader.count_x(), 110);
}

TEST(DspEmulator, VectorMagnitudesFollowTheSelectedAxes) {
  Dsp d;
  d.run(2, wrench(3, 4, 0, 6, 0, 8));
  auto r = d.reader.read_filter(0);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->v1, 5.0, 0.01);
  EXPECT_NEAR(r->v2, 10.0, 0.01);
  d.area.store(offset::kVectAxes, 0x01 | 0x20);  // v1 from fx only, v2 from mz only
  d.run(1, wrench(3, 4, 0, 6, 0, 8));
  r = d.reader.read_filter(0);
  EXPECT_NEAR(r->v1, 3.0, 0.01);
  EXPECT_NEAR(r->v2, 8.0, 0.01);
}

TEST(DspEmulator, RateDataIsTheChangeOverTheDivisor) {
  Dsp d;
  d.area.store(offset::kRateAddress, static_cast<std::uint16_t>(offset::filter(0)));
  d.area.store(offset::kRateDivisor, 8);
  for (int n = 0; n < 80; ++n) d.dsp.step(wrench(0.01 * n, 0, 0, 0, 0, 0));  // 0.01 lb/sample
  EXPECT_NEAR(d.reader.read_rate()[0], 0.08, 0.003);
}

TEST(DspEmulator, DriftNoiseAndImpactShowInTheData) {
  Dsp d;
  Wrench rate = Wrench::Zero();
  rate[2] = 8.0;  // 8 lb/s
  d.dsp.faults().set_drift_rate(rate);
  d.run(800, Wrench::Zero());  // 0.1 s
  EXPECT_NEAR(d.reader.read_filter(0)->wrench[2], 0.8, 0.01);
  d.dsp.faults().set_drift_rate(Wrench::Zero());
  d.dsp.faults().clear_drift();
  Impact impact;
  impact.amplitude[0] = 12.0;
  d.dsp.faults().start_impact(impact);
  d.run(1, Wrench::Zero());
  EXPECT_NEAR(d.reader.read_filter(0)->wrench[0], 12.0, 0.01);
  d.run(2500, Wrench::Zero());  // 0.31 s later the ring is gone
  EXPECT_NEAR(d.reader.read_filter(0)->wrench[0], 0.0, 0.01);
  d.dsp.faults().set_noise(Wrench::Constant(1.0));
  double sum2 = 0;
  for (int i = 0; i < 4000; ++i) {
    d.dsp.step(Wrench::Zero());
    sum2 += std::pow(d.reader.read_filter(0)->wrench[0], 2);
  }
  EXPECT_NEAR(std::sqrt(sum2 / 4000), 1.0, 0.1);
}

TEST(DspScript, EventsApplyAtTheirSample) {
  Dsp d;
  ScriptRunner script(parse_script("0 set 1 2 3 4 5 6\n5 step fx 10\n8 freeze\n", "t"));
  Wrench raw;
  for (int i = 0; i < 6; ++i) raw = script.next(d.dsp);
  EXPECT_EQ(raw[0], 11.0);
  for (int i = 0; i < 4; ++i) d.dsp.step(script.next(d.dsp));
  EXPECT_EQ(d.reader.count_x(), 2);  // samples 6 and 7 ran; the freeze came at 8
}

TEST(DspScript, BadLinesAreRejectedWithFileAndLine) {
  const auto message = [](const std::string& text) {
    try {
      (void)parse_script(text, "s.txt");
    } catch (const ScriptError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("0 set 1 2 3\n"), "s.txt:1: 'set' needs 6 number(s)");
  EXPECT_EQ(message("# ok\n10 wobble\n"), "s.txt:2: unknown verb 'wobble'");
  EXPECT_EQ(message("1 step qx 3\n"), "s.txt:1: unknown axis 'qx' (fx fy fz mx my mz all)");
  EXPECT_EQ(message("-1 freeze\n"), "s.txt:1: sample '-1' must be a whole number >= 0");
  EXPECT_EQ(message("3 freeze now\n"), "s.txt:1: unexpected 'now' after 'freeze'");
  EXPECT_EQ(message("3 slow x\n"), "s.txt:1: 'x' is not a number");
}

}  // namespace
