// Fault injection for missed ALTER deadlines (ctest label `fault`): valsim as its own process
// at the real 28 ms period and default bauds, the host's ALTER scheduler on its own thread.
// Every bound is in cycles or counts.
#include <gtest/gtest.h>

#include <cstdio>

#include "tests/val/alter_link_fixture.hpp"

namespace rac::test {
namespace {

using cell::LinkEventKind;
using cell::LinkState;

void print_figures(cell::AlterScheduler& s, const cell::LinkStatus& st, val::ValsimProcess& v) {
  std::printf("host turnaround: %s\nfull cycle:      %s\n",
              s.monitor().used().summary().to_text().c_str(),
              s.full_cycle().summary().to_text().c_str());
  std::printf(
      "host: requests=%llu repeated=%llu bad_messages=%llu rx_frames=%llu rx_garbage=%llu "
      "rx_bad_check=%llu rx_truncated=%llu\n",
      static_cast<unsigned long long>(st.requests), static_cast<unsigned long long>(st.repeated),
      static_cast<unsigned long long>(st.bad_messages),
      static_cast<unsigned long long>(st.rx.frames),
      static_cast<unsigned long long>(st.rx.garbage_bytes),
      static_cast<unsigned long long>(st.rx.bad_check),
      static_cast<unsigned long long>(st.rx.truncated));
  for (const auto& l : v.control("STATUS")) std::printf("valsim: %s\n", l.c_str());
}

TEST_F(AlterLinkTest, TwoHundredCleanCyclesApplyEveryIncrementOnceInOrder) {
  launch();
  push_commands(1, 200);
  supervise("EXECUTE ALTER, 200");
  const cell::LinkStatus s = wait_for_end(260);
  print_figures(*sched_, s, *valsim_);
  RAC_SKIP_IF_MACHINE_DELAYED(0);
  EXPECT_EQ(s.state, LinkState::kEnded);
  EXPECT_EQ(sched_->monitor().missed(), 0U);
  EXPECT_EQ(sched_->repeated(), 0U);
  EXPECT_FALSE(sched_->fault());
  EXPECT_EQ(valsim_->status_value("late"), 0);
  EXPECT_EQ(valsim_->status_value("repeats"), 0);
  EXPECT_EQ(valsim_->status_value("applied"), 200);
  EXPECT_EQ(seen_completions_.size(), 200U);
  expect_consistent_motion_history();
}

TEST_F(AlterLinkTest, OneLateReplyIsRepeatedAnsweredAndAppliedOnce) {
  launch();
  push_commands(1, 20);
  sched_->stall_replies(sched_->host_budget() + 5 * rt::kNanosPerMilli, 10, 1);
  supervise("EXECUTE ALTER, 20");
  const cell::LinkStatus s = wait_for_end(40);
  RAC_SKIP_IF_MACHINE_DELAYED(1);
  EXPECT_EQ(s.state, LinkState::kEnded);
  EXPECT_EQ(sched_->monitor().missed(), 1U);
  EXPECT_EQ(sched_->repeated(), 1U);
  EXPECT_EQ(s.aborts, 0U);
  EXPECT_FALSE(sched_->fault());
  EXPECT_EQ(valsim_->status_value("late"), 1);
  EXPECT_EQ(valsim_->status_value("repeats"), 1);
  EXPECT_EQ(valsim_->status_value("aborts"), 0);
  expect_consistent_motion_history();
  EXPECT_EQ(seen_completions_.size(), 19U);  // 20 cycles, one of them spent on the repeat
}

TEST_F(AlterLinkTest, TwoLateRepliesAbortTheLinkAndARestartLosesAndRepeatsNothing) {
  launch();
  push_commands(1, 60);
  sched_->stall_replies(sched_->host_budget() + 5 * rt::kNanosPerMilli, 10, 2);
  supervise("EXECUTE ALTER, 30");
  cell::LinkStatus s = wait_for_end(40);
  RAC_SKIP_IF_MACHINE_DELAYED(2);
  EXPECT_EQ(s.state, LinkState::kAborted);
  EXPECT_EQ(s.last_abort, static_cast<std::uint8_t>(val::AbortCode::kReplyTimeout));
  EXPECT_TRUE(sched_->fault());
  EXPECT_TRUE(sched_->safe_state());
  EXPECT_TRUE(s.safe_state);
  const auto abort = event(LinkEventKind::kAbort);
  ASSERT_TRUE(abort.has_value());
  const std::string abort_held =
      expect_seen_within_period(*abort, s.last_request_at, "abort_written_ns", "abort");
  EXPECT_NE(cell::describe(*abort).find("reply timeout"), std::string::npos)
      << cell::describe(*abort);
  EXPECT_EQ(valsim_->status_value("aborts"), 1);
  const std::size_t before_restart = seen_completions_.size();
  EXPECT_EQ(before_restart, 9U);  // commands 1..9; 10 was never applied

  supervise("EXECUTE ALTER, 20");  // the restart: a new handshake, same process
  sched_->clear_fault();
  s = wait_until(
      [](const cell::LinkStatus& st) { return st.sessions == 2 && st.state != LinkState::kActive; },
      40);
  // The restart's session is judged too: a reply the machine held there (VAL counts it late,
  // and only the first session's two were staged) aborts it on the machine's account.
  RAC_SKIP_IF_MACHINE_DELAYED(2);
  EXPECT_EQ(s.state, LinkState::kEnded);
  EXPECT_EQ(s.sessions, 2U);
  EXPECT_GT(seen_completions_.size(), before_restart);
  expect_consistent_motion_history();
  RAC_SKIP_WITH_REASON(abort_held);  // every other check ran; only the abort's timing did not
}

// The first late reply is written after VAL's reply window closed but while VAL is still
// sending its repeat: it answers the request before, so it must not pass for the repeat's
// answer (same seq) and hide the second late reply.
TEST_F(AlterLinkTest, ALateReplyThatLandsDuringTheRepeatDoesNotAnswerTheRepeat) {
  launch();
  push_commands(1, 60);
  sched_->stall_replies(sched_->host_budget() + 15 * rt::kNanosPerMilli / 2, 10, 2);
  supervise("EXECUTE ALTER, 30");
  const cell::LinkStatus s = wait_for_end(40);
  RAC_SKIP_IF_MACHINE_DELAYED(2);
  EXPECT_EQ(s.state, LinkState::kAborted);
  EXPECT_EQ(s.last_abort, static_cast<std::uint8_t>(val::AbortCode::kReplyTimeout));
  EXPECT_EQ(valsim_->status_value("late"), 2);
  EXPECT_EQ(valsim_->status_value("aborts"), 1);
  EXPECT_GE(valsim_->status_value("stale"), 1) << "the first late reply was dropped as stale";
  EXPECT_EQ(seen_completions_.size(), 9U);
}

TEST_F(AlterLinkTest, NearMissesAreCountedAndTwoInARowRaiseTheFault) {
  launch();
  push_commands(1, 24);
  const rt::Nanos stall = sched_->host_budget() * 6 / 10;
  sched_->stall_replies(stall, 5, 1);
  supervise("EXECUTE ALTER, 24");
  (void)wait_until([&](const cell::LinkStatus&) { return sched_->cycles_answered() >= 8; }, 20);
  EXPECT_EQ(sched_->monitor().near_misses(), 1U);
  EXPECT_FALSE(sched_->fault());
  sched_->stall_replies(stall, sched_->cycles_answered() + 3, 2);
  const cell::LinkStatus s = wait_for_end(30);
  RAC_SKIP_IF_MACHINE_DELAYED(0);
  EXPECT_EQ(sched_->monitor().near_misses(), 3U);
  EXPECT_EQ(sched_->monitor().missed(), 0U);
  EXPECT_TRUE(sched_->fault());
  EXPECT_TRUE(s.safe_state);
  EXPECT_TRUE(event(LinkEventKind::kDeadlineFault).has_value());
  EXPECT_EQ(s.state, LinkState::kEnded);
  EXPECT_EQ(valsim_->status_value("late"), 0);
  EXPECT_EQ(valsim_->status_value("aborts"), 0);
}

TEST_F(AlterLinkTest, GarbageBadChecksTruncatedAndHugeFramesAreRejectedAndCountedOnBothSides) {
  launch({"--fault", "garbage@5:50", "--fault", "badcheck@8", "--fault", "truncate@12", "--fault",
          "oversize@16:10240"});
  cell::HostFaultPlan corrupt;
  corrupt.corrupt_first = 17;  // one of the host's replies goes out with a bad check byte
  corrupt.corrupt_count = 1;
  sched_->inject_faults(corrupt);
  push_commands(1, 40);
  supervise("EXECUTE ALTER, 24");
  cell::LinkStatus s = wait_for_end(40);
  RAC_SKIP_IF_MACHINE_DELAYED(3);
  EXPECT_EQ(s.state, LinkState::kEnded) << "one lost message at a time: the link survives";
  EXPECT_GE(s.rx.garbage_bytes, 50U);
  EXPECT_EQ(s.rx.bad_check, 1U);
  EXPECT_EQ(s.rx.truncated, 1U);
  EXPECT_EQ(s.rx.oversize, 1U);
  EXPECT_EQ(valsim_->status_value("rx_bad_check"), 1);
  EXPECT_EQ(valsim_->status_value("late"), 3);
  EXPECT_EQ(valsim_->status_value("repeats"), 3);
  EXPECT_EQ(valsim_->status_value("aborts"), 0);
  EXPECT_FALSE(sched_->fault());

  // Lose a request and its repeat: the reply is late twice, VAL aborts.
  (void)valsim_->control("FAULT CLEAR");
  (void)valsim_->control("FAULT badcheck@3");
  (void)valsim_->control("FAULT badcheck@4");
  supervise("EXECUTE ALTER, 10");
  // Two lost requests leave VAL silent for almost three periods before its abort: the host
  // may first report silence (safe state either way); the abort settles the link.
  s = wait_until(
      [](const cell::LinkStatus& st) {
        return st.sessions == 2 && st.state == LinkState::kAborted;
      },
      20);
  EXPECT_EQ(s.state, LinkState::kAborted);
  EXPECT_EQ(s.last_abort, static_cast<std::uint8_t>(val::AbortCode::kReplyTimeout));
  EXPECT_EQ(s.rx.bad_check, 3U);
  EXPECT_TRUE(sched_->safe_state());
  expect_consistent_motion_history();
}

TEST_F(AlterLinkTest, ALineBreakIsDetectedWithinOnePeriodWithAClearError) {
  launch({"--fault", "break@10"});
  push_commands(1, 20);
  supervise("EXECUTE ALTER");
  const cell::LinkStatus s = wait_for_end(20);
  EXPECT_EQ(s.state, LinkState::kLineBroken);
  EXPECT_TRUE(s.safe_state);
  const auto broken = event(LinkEventKind::kLineBroken);
  ASSERT_TRUE(broken.has_value());
  const std::string hangup_held =
      expect_seen_within_period(*broken, s.last_request_at, "line_closed_ns", "hang-up");
  EXPECT_NE(cell::describe(*broken).find("line broken"), std::string::npos)
      << cell::describe(*broken);
  ASSERT_EQ(seen_completions_.size(), 9U);  // 1..8 confirmed; 9 sent, its fate unknown
  EXPECT_EQ(seen_completions_[7].outcome, cell::CompletionOutcome::kApplied);
  EXPECT_EQ(seen_completions_[8].outcome, cell::CompletionOutcome::kUnconfirmed);
  EXPECT_EQ(seen_completions_[8].command_seq, 9U);
  RAC_SKIP_WITH_REASON(hangup_held);  // every other check ran; only the break's timing did not
}

TEST_F(AlterLinkTest, ASilentValIsDetectedWithinTwoPeriods) {
  launch({"--fault", "silent@10"});
  push_commands(1, 20);
  supervise("EXECUTE ALTER");
  const cell::LinkStatus s =
      wait_until([](const cell::LinkStatus& st) { return st.state == LinkState::kSilent; }, 20);
  EXPECT_EQ(s.state, LinkState::kSilent);
  EXPECT_TRUE(s.safe_state);
  EXPECT_TRUE(sched_->fault());
  const auto silence = event(LinkEventKind::kSilence);
  ASSERT_TRUE(silence.has_value());
  // The first missing request was due one period after the last one read.
  EXPECT_LE(silence->time - (s.last_request_at + period()), 2 * period());
  EXPECT_GE(silence->time - s.last_request_at, 2 * period()) << "one lost request is not silence";
  EXPECT_NE(cell::describe(*silence).find("silent"), std::string::npos);
  EXPECT_EQ(seen_completions_.size(), 8U);  // 9 was sent; its fate is not known yet
  supervise("ABORT");  // the operator stops the program: VAL's abort says what it applied
  const cell::LinkStatus end =
      wait_until([](const cell::LinkStatus& st) { return st.state == LinkState::kAborted; }, 10);
  EXPECT_EQ(end.state, LinkState::kAborted);
  EXPECT_EQ(end.last_abort, static_cast<std::uint8_t>(val::AbortCode::kProgramStopped));
  EXPECT_EQ(seen_completions_.size(), 9U);
  expect_consistent_motion_history();
}

}  // namespace
}  // namespace rac::test
