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
  EXPECT_TRUE(proper(run.result(0))) << run.insertion(0).dump();  // the link survived it
}

// Why a real-clock run tells nothing about the host, or "" when it does: the simulated VAL
// started cycles late (its CPU was taken), or it saw more late replies than the host itself
// measured past its budget (the machine held a reply in the pty's transport, see
// io/val/serial_line.hpp: the host answered in time).
std::string machine_decided(const CampaignRun& run) {
  auto val = simulator_status(run);
  const long long starts = val["late_starts"];
  const long long val_late = val["late"];
  const long long host_late = run.report.at("alter").at("late").get<long long>();
  if (starts == 0 && val_late <= host_late) return "";
  return "VAL started " + std::to_string(starts) + " cycles late and saw " +
         std::to_string(val_late) + " late replies where the host measured " +
         std::to_string(host_late) + " past its budget (transport delay up to " +
         std::to_string(val["late_delay_max_us"]) + " us)";
}

// alter-stall acts in real time. A run the machine decided (above) tells nothing about the
// host: run again, twice at most, then skip saying why.
std::unique_ptr<CampaignRun> real_clock_run(const std::string& injects, std::string& why) {
  static rac::test::TempDir cfg;
  static const auto config = config_with(
      cfg, {{"max_steps = 400", "max_steps = 6"}, {"stale_cycles = 40 ", "stale_cycles = 800 "}});
  for (int i = 0; i < 3; ++i) {
    auto run = std::make_unique<CampaignRun>();
    run_campaign(*run, "circular-chamfered", "--clock real --insertions 1 " + injects, config);
    if (!run->report.contains("alter")) return run;  // the test's assertions say what failed
    why = machine_decided(*run);
    if (why.empty()) return run;
  }
  return nullptr;
}

#define RAC_REAL_CLOCK_RUN(run, injects)         \
  std::string why;                               \
  const auto run = real_clock_run(injects, why); \
  if (!run) GTEST_SKIP() << "the machine decided all 3 runs; the last: " << why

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

TEST(FaultsOnce, ANearMissStreakIsItsOwnCause) {
  // 11 ms of a ~15 ms host budget: above the near-miss share (0.5), within the deadline.
  RAC_REAL_CLOCK_RUN(run, "--inject alter-stall@cycle=40,count=3:11ms");
  EXPECT_GE(run->report.at("alter").at("near_misses").get<int>(), 2) << run->all_events();
  EXPECT_EQ(run->result(0), "alter_near_misses") << run->insertion(0).dump() << run->all_events();
  EXPECT_EQ(run->count_faults("safety_trip", "alter_near_misses"), 1) << run->all_events();
  EXPECT_EQ(run->count_faults("safety_trip", "alter_abort"), 0) << run->all_events();
}

}  // namespace
}  // namespace rac::test::faults
