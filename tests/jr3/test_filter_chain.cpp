// The filter chain, checked through `jr3sim --replay IN.csv --filter K --out OUT.csv`: DC gain,
// attenuation at 4× each stage's cut-off, a step's 50 % delay, and each stage's update rate.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "io/jr3/csv_replay.hpp"
#include "io/jr3/filter_chain.hpp"
#include "rt/core/process/child_process.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

// Runs jr3sim with `args` to its end. @return its exit code (-1: a signal ended it).
int run_jr3sim(std::vector<std::string> args) {
  args.insert(args.begin(), (rac::test::bin_dir() / "jr3sim").string());
  return rac::rt::ChildProcess(std::move(args)).wait().code;
}
using rac::jr3::FilterChain;
using rac::jr3::TimedWrench;
using rac::jr3::Wrench;

std::vector<TimedWrench> run_filter(const std::vector<TimedWrench>& in, int k) {
  rac::test::TempDir dir;
  const auto in_path = (dir / "in.csv").string();
  const auto out_path = (dir / "out.csv").string();
  rac::jr3::write_wrench_csv(in_path, in);
  const int status =
      run_jr3sim({"--replay", in_path, "--filter", std::to_string(k), "--out", out_path});
  EXPECT_EQ(status, 0);
  return rac::jr3::load_wrench_csv(out_path);
}

TimedWrench row(double t, double v) { return {t, Wrench::Constant(v)}; }

class FilterStage : public ::testing::TestWithParam<int> {};

TEST_P(FilterStage, StepHasUnityDcGainAHalfwayDelayInRangeAndUpdatesAtItsDecimatedRate) {
  const int k = GetParam();
  const double fc = FilterChain::cutoff_hz(k);
  const double t_step = 0.01;
  const double end = t_step + 8.0 / fc;
  const auto out =
      run_filter({row(0, 0), row(t_step - 1.0 / 8000, 0), row(t_step, 10), row(end, 10)}, k);
  ASSERT_GT(out.size(), 100u);
  // DC gain 1 ± 0.5 % on every channel.
  for (int ch = 0; ch < 6; ++ch) EXPECT_NEAR(out.back().wrench[ch], 10.0, 0.05) << "channel " << ch;
  // 50 % crossing between 0.1 and 1.5 × 1/fc after the step.
  double crossing = -1;
  for (const auto& r : out) {
    if (r.wrench[0] >= 5.0) {
      crossing = r.t - t_step;
      break;
    }
  }
  EXPECT_GE(crossing, 0.1 / fc);
  EXPECT_LE(crossing, 1.5 / fc);
  // Output changes only on the samples where the stage updates: (n + 1) % 4^(k-1) == 0.
  const std::size_t dec = FilterChain::decimation(k);
  std::size_t changes = 0;
  for (std::size_t n = 1; n < out.size(); ++n) {
    if (out[n].wrench[0] != out[n - 1].wrench[0]) {
      ++changes;
      EXPECT_EQ((n + 1) % dec, 0u) << "filter " << k << " changed at sample " << n;
    }
  }
  EXPECT_GT(changes, 5u);
}

TEST_P(FilterStage, SineAtFourTimesTheCutoffIsAttenuatedByAtLeast12Db) {
  const int k = GetParam();
  const double fc = FilterChain::cutoff_hz(k);
  const double f = 4.0 * fc;
  const double rate = 32.0 * f;  // resampled to 8 kHz by jr3sim (linear: < 0.2 % error)
  const double settle = 8.0 / fc;
  const double end = settle + 20.0 / f;
  std::vector<TimedWrench> in;
  for (std::size_t n = 0; static_cast<double>(n) / rate <= end; ++n) {
    const double t = static_cast<double>(n) / rate;
    in.push_back(row(t, 10.0 * std::sin(2 * std::numbers::pi * f * t)));
  }
  const auto out = run_filter(in, k);
  double amplitude = 0;
  for (const auto& r : out) {
    if (r.t >= settle) amplitude = std::max(amplitude, std::abs(r.wrench[0]));
  }
  const double attenuation_db = 20.0 * std::log10(10.0 / std::max(amplitude, 1e-9));
  EXPECT_GE(attenuation_db, 12.0) << "filter " << k << " amplitude " << amplitude;
}

INSTANTIATE_TEST_SUITE_P(AllSixStages, FilterStage, ::testing::Range(1, 7));

TEST(FilterChainOffline, FilterZeroIsTheInputUnfilteredAndOutputIsCausal) {
  // An impulse at sample 100: no filter output may move before it.
  std::vector<TimedWrench> in;
  for (int n = 0; n < 400; ++n) in.push_back(row(n / 8000.0, n == 100 ? 10.0 : 0.0));
  const auto f0 = run_filter(in, 0);
  ASSERT_EQ(f0.size(), in.size());
  EXPECT_NEAR(f0[100].wrench[0], 10.0, 0.002);
  EXPECT_EQ(f0[99].wrench[0], 0.0);
  const auto f1 = run_filter(in, 1);
  for (int n = 0; n < 100; ++n) EXPECT_EQ(f1[static_cast<std::size_t>(n)].wrench[0], 0.0);
  EXPECT_NE(f1[100].wrench[0], 0.0);
}

TEST(FilterChainOffline, BadInputFileIsRejectedWithItsLineNamed) {
  rac::test::TempDir dir;
  const auto in_path = (dir / "bad.csv").string();
  {
    std::FILE* f = std::fopen(in_path.c_str(), "w");
    std::fputs("t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n0.1,1,2,x,4,5,6\n", f);
    std::fclose(f);
  }
  EXPECT_THROW(rac::jr3::load_wrench_csv(in_path), rac::jr3::CsvError);
  try {
    rac::jr3::load_wrench_csv(in_path);
  } catch (const rac::jr3::CsvError& e) {
    EXPECT_NE(std::string(e.what()).find(":3: field 'fz'"), std::string::npos) << e.what();
  }
  // Bad input is a usage error (cli/cli.hpp: 0 ok, 1 failure, 2 usage).
  EXPECT_EQ(run_jr3sim({"--replay", in_path, "--filter", "3", "--out", (dir / "out.csv").string()}),
            2);
}

}  // namespace
