// Issue 14 items 3 and 4, end to end: every planned fault fires, and each exactly once. A
// cycle-numbered fault that ends a session is not planned again for the next one; a second
// alter-stall does not replace the first; count=N streaks reach their own causes.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "tests/cell/fault_campaign_run.hpp"

namespace rac::test::faults {
namespace {

bool proper(const std::string& result) {
  static const std::set<std::string> kProper{"ok", "timeout", "oscillation"};
  return kProper.count(result) != 0;
}

TEST(FaultsOnce, ACycleFaultThatAbortsASessionDoesNotFireAgainInTheNext) {
  CampaignRun run;
  run_campaign(run, "circular-chamfered",
               "--insertions 3 --inject drop-request@cycle=100 --inject drop-request@cycle=101");
  ASSERT_EQ(run.report.at("insertions").size(), 3u) << run.output;
  EXPECT_EQ(run.result(0), "alter_abort") << run.insertion(0).dump();
  EXPECT_TRUE(proper(run.result(1))) << run.insertion(1).dump() << run.all_events();
  EXPECT_TRUE(proper(run.result(2))) << run.insertion(2).dump() << run.all_events();
  EXPECT_EQ(run.count_events(" as VAL fault drop@"), 2) << run.all_events();
}

TEST(FaultsOnce, AnOversizedFrameIsCountedInTheLinkCounters) {
  CampaignRun run;
  run_campaign(run, "circular-chamfered", "--insertions 1 --inject oversize-frame@cycle=30");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.count_events(" rx_oversize=1"), 1) << run.all_events();
  EXPECT_TRUE(proper(run.result(0))) << run.insertion(0).dump();  // the link survived it
}

// The simulated VAL's own counters (its STATUS line in cellsim.log).
long long simulator_late_starts(const CampaignRun& run) {
  std::istringstream log(read_file(run.dir / "cellsim.log"));
  long long late = 0;
  for (std::string line; std::getline(log, line);) {
    const auto at = line.find(" late_starts=");
    if (line.rfind("STATUS ", 0) == 0 && at != std::string::npos) {
      late = std::atoll(line.c_str() + at + 13);
    }
  }
  return late;
}

// alter-stall acts in real time. A run in which the simulated VAL itself started cycles late
// (a machine too loaded for real time) tells nothing about the host: run again, twice at most,
// then skip saying so.
std::unique_ptr<CampaignRun> real_clock_run(const std::string& injects) {
  static rac::test::TempDir cfg;
  static const auto config = config_with(
      cfg, {{"max_steps = 400", "max_steps = 6"}, {"stale_cycles = 40 ", "stale_cycles = 800 "}});
  std::unique_ptr<CampaignRun> run;
  for (int i = 0; i < 3; ++i) {
    run = std::make_unique<CampaignRun>();
    run_campaign(*run, "circular-chamfered", "--clock real --insertions 1 " + injects, config);
    if (simulator_late_starts(*run) == 0) return run;
  }
  return nullptr;
}

TEST(FaultsOnce, TwoAlterStallsBothFireLateTwiceAborts) {
  const auto run =
      real_clock_run("--inject alter-stall@cycle=40:35ms --inject alter-stall@cycle=41:35ms");
  if (!run) GTEST_SKIP() << "the simulated VAL started cycles late in every run (machine stalled)";
  ASSERT_EQ(run->report.at("insertions").size(), 1u) << run->output;
  EXPECT_GE(run->report.at("alter").at("late").get<int>(), 2) << run->all_events();
  EXPECT_EQ(run->result(0), "alter_abort") << run->insertion(0).dump() << run->all_events();
  EXPECT_EQ(run->count_events(" safety alter_abort "), 1) << run->all_events();
}

TEST(FaultsOnce, ALateTwiceStreakAborts) {
  const auto run = real_clock_run("--inject alter-stall@cycle=40,count=2:35ms");
  if (!run) GTEST_SKIP() << "the simulated VAL started cycles late in every run (machine stalled)";
  EXPECT_GE(run->report.at("alter").at("late").get<int>(), 2) << run->all_events();
  EXPECT_EQ(run->result(0), "alter_abort") << run->insertion(0).dump() << run->all_events();
}

TEST(FaultsOnce, ANearMissStreakIsItsOwnCause) {
  // 11 ms of a ~15 ms host budget: above the near-miss share (0.5), within the deadline.
  const auto run = real_clock_run("--inject alter-stall@cycle=40,count=3:11ms");
  if (!run) GTEST_SKIP() << "the simulated VAL started cycles late in every run (machine stalled)";
  EXPECT_GE(run->report.at("alter").at("near_misses").get<int>(), 2) << run->all_events();
  EXPECT_EQ(run->result(0), "alter_near_misses") << run->insertion(0).dump() << run->all_events();
  EXPECT_EQ(run->count_events(" safety alter_near_misses "), 1) << run->all_events();
  EXPECT_EQ(run->count_events(" safety alter_abort "), 0) << run->all_events();
}

}  // namespace
}  // namespace rac::test::faults
