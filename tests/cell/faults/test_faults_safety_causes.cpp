// Issue 14 items 2, 4 and 16 and issue 15, end to end (`rac campaign` against cellsim): a VAL
// e-stop is its own safety cause that ends the campaign for the operator, a near-miss streak on
// the ALTER deadline is its own cause (never alter_abort), and the motion envelope refuses a
// move that would leave the box around the start pose, before it is sent.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "tests/cell/faults/fault_campaign_run.hpp"

namespace rac::test::faults {
namespace {

TEST(FaultsSafetyCauses, AValEStopIsItsOwnCauseAndEndsTheCampaignForTheOperator) {
  CampaignRun run;
  run_campaign(run, "circular-chamfered", "--insertions 3 --inject val-estop@cycle=30");
  ASSERT_EQ(run.report.at("insertions").size(), 3u) << run.output;
  EXPECT_EQ(run.result(0), "val_estop") << run.insertion(0).dump();
  EXPECT_EQ(run.count_faults("safety_trip", "val_estop"), 1) << run.all_events();
  EXPECT_EQ(run.count_faults("safety_trip", "alter_abort"), 0) << run.all_events();
  for (std::size_t i = 1; i < 3; ++i) {  // no automatic reset and resume after VAL's e-stop
    EXPECT_EQ(run.result(i), "stopped") << run.insertion(i).dump();
    EXPECT_NE(run.insertion(i).at("comment").get<std::string>().find("val_estop"),
              std::string::npos)
        << run.insertion(i).dump();
  }
}

TEST(FaultsSafetyCauses, ANearMissStreakEndsTheInsertionWithItsOwnCause) {
  // 11 ms of a ~15 ms host budget, three replies in a row: above the near-miss share (0.5),
  // within the deadline, so VAL never aborts; the deadline monitor's streak is the host's.
  RAC_REAL_CLOCK_RUN(run, "--inject alter-stall@cycle=40,count=3:11ms");
  ASSERT_EQ(run->report.at("insertions").size(), 1u) << run->output;
  EXPECT_GE(run->report.at("alter").at("near_misses").get<int>(), 2) << run->all_events();
  EXPECT_EQ(run->report.at("alter").at("aborts").get<int>(), 0) << run->all_events();
  EXPECT_EQ(run->result(0), "alter_near_misses") << run->insertion(0).dump() << run->all_events();
  const auto trips = run->faults("safety_trip", "alter_near_misses");
  ASSERT_EQ(trips.size(), 1u) << run->all_events();
  EXPECT_EQ(trips[0].at("insertion"), 1) << trips[0];
  EXPECT_GT(trips[0].at("time_s").get<double>(), 0) << trips[0];
  EXPECT_EQ(run->count_faults("safety_trip", "alter_abort"), 0) << run->all_events();
  EXPECT_EQ(run->count_faults("safety_trip"), 1) << "the streak alone tripped" << run->all_events();
  EXPECT_EQ(run->count_faults("link_event", "alter_near_misses"), 1) << run->all_events();
}

// The arm's VAL pose (x, y) of every confirmed step in insertion `index`'s trace.
std::vector<std::pair<double, double>> trace_xy(const CampaignRun& run, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "insertion-%03d.csv", index);
  std::istringstream csv(read_file(run.dir / "traces" / name));
  std::vector<std::pair<double, double>> out;
  std::string line;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) {
    std::vector<std::string> f{""};
    for (const char c : line) {
      if (c == ',') {
        f.emplace_back();
      } else {
        f.back() += c;
      }
    }
    if (f.size() < 7) continue;
    out.emplace_back(std::stod(f[f.size() - 7]), std::stod(f[f.size() - 6]));
  }
  return out;
}

TEST(FaultsSafetyCauses, TheMotionEnvelopeRefusesAMoveBeforeItIsSentWhateverTheProfile) {
  // A 0.5 mm lateral box around a start 2.5 mm off the hole: the alignment the NNC needs
  // would leave it, so the envelope must stop it (the profile knows nothing of the box).
  rac::test::TempDir cfg;
  const auto config = config_with(cfg, {{"lateral_mm = 15.0", "lateral_mm = 0.5"}});
  std::ofstream(config / "campaigns" / "envelope-test.toml")
      << "parts = \"circular-chamfered\"\nkb = \"kb/pkb_chamfered.csv\"\nseed = 1\n\n"
         "[[insertion]]\noffset = [-2.5, -2.5, 0.0]\nlearning = \"OFF\"\nrepeat = 1\n";
  CampaignRun run;
  run_campaign(run, "envelope-test", "", config);
  ASSERT_EQ(run.report.at("insertions").size(), 1u) << run.output;
  EXPECT_EQ(run.result(0), "motion_envelope") << run.insertion(0).dump() << run.all_events();
  EXPECT_EQ(run.count_faults("safety_trip", "motion_envelope"), 1) << run.all_events();
  EXPECT_EQ(run.count_events("motion envelope: a move was refused before it was sent: lateral"), 1)
      << run.all_events();
  const auto refused = run.faults("motion_envelope", "motion_envelope");
  ASSERT_EQ(refused.size(), 1u) << run.all_events();
  EXPECT_EQ(refused[0].at("insertion"), 1) << refused[0];
  EXPECT_GT(refused[0].at("value").get<double>(), 0.5) << "the excursion beyond the limit";
  for (const auto& [x, y] : trace_xy(run, 1)) {
    EXPECT_LE(std::abs(x), 0.5 + 1e-6) << "VAL moved outside the envelope";
    EXPECT_LE(std::abs(y), 0.5 + 1e-6) << "VAL moved outside the envelope";
  }
}

}  // namespace
}  // namespace rac::test::faults
