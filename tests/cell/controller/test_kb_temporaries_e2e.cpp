// Issue 14 item 14 through `rac campaign`: a save killed half-way (SIGKILL, power) leaves its
// hidden temporary next to the EKB; the next start removes those of dead processes and keeps a
// live process's (its save may be under way), and the log says how many went.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include "tests/cell/faults/fault_campaign_run.hpp"

namespace rac::test::faults {
namespace {

// A pid that ran and is gone: a child that exited and was reaped.
pid_t a_dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

TEST(KbTemporariesAtStart, AStartRemovesTheTemporariesOfDeadSavesAndKeepsALiveOnes) {
  CampaignRun run;
  const auto dead = run.dir / (".ekb.kb.tmp." + std::to_string(a_dead_pid()) + ".0");
  const auto live = run.dir / (".ekb.kb.tmp." + std::to_string(::getpid()) + ".0");
  const auto other = run.dir / ".notes.tmp.1.0";  // not the EKB's naming: never touched
  for (const auto& p : {dead, live, other}) std::ofstream(p) << "half a knowledge base\n";
  run_campaign(run, "circular-chamfered", "--insertions 1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dead)) << "a dead save's temporary was left";
  EXPECT_TRUE(std::filesystem::exists(live)) << "a live process's temporary was removed";
  EXPECT_TRUE(std::filesystem::exists(other));
  EXPECT_EQ(run.count_events("removed 1 stale knowledge-base temporary file(s)"), 1)
      << run.all_events();
}

}  // namespace
}  // namespace rac::test::faults
