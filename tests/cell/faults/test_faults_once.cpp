// Issue 14 items 3 and 4, end to end: every planned fault fires, and each exactly once. A
// cycle-numbered fault that ends a session is not planned again for the next one; a second
// alter-stall does not replace the first; a late-twice streak aborts (the near-miss streak's
// own cause: test_faults_safety_causes.cpp).
#include <gtest/gtest.h>

#include <set>

#include "tests/cell/faults/fault_campaign_run.hpp"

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
  EXPECT_EQ(run.count_faults("fault_injected", "drop-request"), 2) << run.all_events();
}

// The issue's second case: two corrupt frames in a row abort the session (VAL gets no reply to
// either request), and neither fires again in the two sessions after it.
TEST(FaultsOnce, TwoCorruptFramesThatAbortASessionDoNotFireAgainInTheNext) {
  CampaignRun run;
  run_campaign(run, "circular-chamfered",
               "--insertions 3 --inject frame-corrupt@cycle=100 --inject frame-corrupt@cycle=101");
  ASSERT_EQ(run.report.at("insertions").size(), 3u) << run.output;
  EXPECT_EQ(run.result(0), "alter_abort") << run.insertion(0).dump();
  EXPECT_TRUE(proper(run.result(1))) << run.insertion(1).dump() << run.all_events();
  EXPECT_TRUE(proper(run.result(2))) << run.insertion(2).dump() << run.all_events();
  EXPECT_EQ(run.count_events(" as VAL fault badcheck@"), 2) << run.all_events();
  EXPECT_EQ(run.count_faults("fault_injected", "frame-corrupt"), 2) << run.all_events();
}

TEST(FaultsOnce, AnOversizedFrameIsCountedInTheLinkCounters) {
  CampaignRun run;
  run_campaign(run, "circular-chamfered", "--insertions 1 --inject oversize-frame@cycle=30");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.count_events(" rx_oversize=1"), 1) << run.all_events();
  // The report too (issue 14 item 10: "no counter or report shows them").
  EXPECT_EQ(run.report.at("alter").at("link").at("rx_oversize").get<int>(), 1) << run.output;
  EXPECT_TRUE(proper(run.result(0))) << run.insertion(0).dump();  // the link survived it
}

TEST(FaultsOnce, TwoAlterStallsBothFireLateTwiceAborts) {
  RAC_REAL_CLOCK_RUN(run, "--inject alter-stall@cycle=40:35ms --inject alter-stall@cycle=41:35ms");
  ASSERT_EQ(run->report.at("insertions").size(), 1u) << run->output;
  EXPECT_GE(run->report.at("alter").at("late").get<int>(), 2) << run->all_events();
  EXPECT_EQ(run->result(0), "alter_abort") << run->insertion(0).dump() << run->all_events();
  EXPECT_EQ(run->count_faults("safety_trip", "alter_abort"), 1) << run->all_events();
}

TEST(FaultsOnce, ALateTwiceStreakAborts) {
  RAC_REAL_CLOCK_RUN(run, "--inject alter-stall@cycle=40,count=2:35ms");
  EXPECT_GE(run->report.at("alter").at("late").get<int>(), 2) << run->all_events();
  EXPECT_EQ(run->result(0), "alter_abort") << run->insertion(0).dump() << run->all_events();
}

}  // namespace
}  // namespace rac::test::faults
