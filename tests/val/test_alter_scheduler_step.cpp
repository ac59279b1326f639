// The ALTER scheduler one step at a time against a scripted VAL over a real pty pair.
#include <gtest/gtest.h>

#include "rt/cell/alter/alter_scheduler.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/val/scripted_val.hpp"

namespace rac::cell {
namespace {

using val::Increment;
using val::PathReply;
using val::PathRequest;

constexpr rt::Nanos kWait = 200 * rt::kNanosPerMilli;

class AlterSchedulerStep : public ::testing::Test {
 protected:
  AlterSchedulerStep()
      : commands_(16),
        completions_(16),
        events_(256),
        sched_(config(), vals_.host_line(), rt::real_clock(), commands_, completions_, status_,
               &events_) {}

  static AlterSchedulerConfig config() {
    AlterSchedulerConfig c;
    c.max_linear_step = 1.0;
    c.max_angle_step = 0.5;
    return c;
  }

  void start(val::AlterMode mode = {}) {
    vals_.send(val::AlterStart{mode});
    ASSERT_EQ(sched_.step(kWait), StepResult::kHandled);
    EXPECT_EQ(vals_.receive_as<val::Ack>().mode, mode);
  }
  PathReply request(std::uint8_t seq, std::uint8_t last_applied, bool repeated = false,
                    val::Pose pose = {}) {
    vals_.send(PathRequest{repeated, seq, last_applied, val::kStatusMoving, pose});
    EXPECT_EQ(sched_.step(kWait), StepResult::kHandled);
    return vals_.receive_as<PathReply>();
  }
  void push(std::uint64_t seq, Increment inc) { ASSERT_TRUE(commands_.try_push({seq, inc})); }
  bool has_event(LinkEventKind kind) {
    bool found = false;
    while (auto e = events_.try_pop()) found = found || e->kind == kind;
    return found;
  }

  test::ScriptedVal vals_;
  rt::SpscChannel<MotionCommand> commands_;
  rt::SpscChannel<MotionCompletion> completions_;
  rt::SpscChannel<LinkEvent> events_;
  rt::Mailbox<LinkStatus> status_;
  AlterScheduler sched_;
};

TEST_F(AlterSchedulerStep, AcknowledgesAlterStartAndReportsTheBudget) {
  start({val::AlterFrame::kTool, val::Accumulation::kCumulative});
  const LinkStatus s = status_.read();
  EXPECT_EQ(s.state, LinkState::kActive);
  EXPECT_EQ(s.sessions, 1U);
  EXPECT_NEAR(rt::to_millis(s.host_budget), 16.021, 0.001);
  EXPECT_TRUE(has_event(LinkEventKind::kAlterStarted));
}

TEST_F(AlterSchedulerStep, AnswersWithZeroWhenNoCommandIsPending) {
  start();
  const PathReply r = request(1, 0);
  EXPECT_EQ(r.seq, 1);
  EXPECT_EQ(r.flags, 0);
  EXPECT_TRUE(r.values.is_zero());
}

TEST_F(AlterSchedulerStep, SendsEachCommandInExactlyOneReplyAndConfirmsItByLastApplied) {
  start();
  push(1, {0.4, 0, 0, 0, 0, 0});
  push(2, {0, 0.3, 0, 0, 0, 0});
  const PathReply r1 = request(1, 0);
  EXPECT_EQ(r1.flags, val::kFlagCommand);
  EXPECT_DOUBLE_EQ(r1.values.dx, 0.4);
  EXPECT_FALSE(completions_.try_pop().has_value());
  const PathReply again = request(1, 0, true);  // VAL saw the reply late: same reply again
  EXPECT_DOUBLE_EQ(again.values.dx, 0.4);
  EXPECT_DOUBLE_EQ(again.values.dy, 0.0);
  const PathReply r2 = request(2, 1, false, {0.4, 0, 0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(r2.values.dy, 0.3);
  const auto c1 = completions_.try_pop();
  ASSERT_TRUE(c1.has_value());
  EXPECT_EQ(c1->command_seq, 1U);
  EXPECT_EQ(c1->request_seq, 1U);
  EXPECT_EQ(c1->outcome, CompletionOutcome::kApplied);
  EXPECT_DOUBLE_EQ(c1->pose.x, 0.4);
  EXPECT_FALSE(completions_.try_pop().has_value());
  EXPECT_EQ(sched_.repeated(), 1U);
  EXPECT_EQ(status_.read().requests, 3U);
}

TEST_F(AlterSchedulerStep, ClampsToThePerCycleLimitsAndSaysSo) {
  start();
  push(1, {5.0, -0.2, 0, 0, -3.0, 0.1});
  const PathReply r = request(1, 0);
  EXPECT_EQ(r.flags, val::kFlagCommand | val::kFlagClamped);
  EXPECT_DOUBLE_EQ(r.values.dx, 1.0);
  EXPECT_DOUBLE_EQ(r.values.dy, -0.2);
  EXPECT_DOUBLE_EQ(r.values.dry, -0.5);
  EXPECT_DOUBLE_EQ(r.values.drz, 0.1);
  (void)request(2, 1);
  const auto c = completions_.try_pop();
  ASSERT_TRUE(c.has_value());
  EXPECT_TRUE(c->clamped);
  EXPECT_DOUBLE_EQ(c->sent.dx, 1.0);
  EXPECT_EQ(status_.read().clamped, 1U);
  EXPECT_TRUE(has_event(LinkEventKind::kClamped));
}

TEST_F(AlterSchedulerStep, SafeStateForcesZeroAndKeepsCommandsQueued) {
  start();
  push(1, {0.4, 0, 0, 0, 0, 0});
  sched_.set_safe_state(true);
  const PathReply r = request(1, 0);
  EXPECT_EQ(r.flags, val::kFlagSafeState);
  EXPECT_TRUE(r.values.is_zero());
  sched_.set_safe_state(false);
  EXPECT_DOUBLE_EQ(request(2, 1).values.dx, 0.4);
}

TEST_F(AlterSchedulerStep, AbortRaisesTheFaultAndTheUnappliedCommandIsSentFirstAfterRestart) {
  start();
  push(1, {0.1, 0, 0, 0, 0, 0});
  push(2, {0.2, 0, 0, 0, 0, 0});
  push(3, {0.3, 0, 0, 0, 0, 0});
  (void)request(1, 0);
  (void)request(2, 1);                                          // confirms 1, carries 2
  vals_.send(val::Abort{val::AbortCode::kReplyTimeout, 2, 1});  // 2 was not applied
  ASSERT_EQ(sched_.step(kWait), StepResult::kHandled);
  EXPECT_TRUE(sched_.fault());
  EXPECT_TRUE(sched_.safe_state());
  LinkStatus s = status_.read();
  EXPECT_EQ(s.state, LinkState::kAborted);
  EXPECT_EQ(s.last_abort, static_cast<std::uint8_t>(val::AbortCode::kReplyTimeout));
  EXPECT_TRUE(has_event(LinkEventKind::kAbort));
  ASSERT_EQ(completions_.try_pop()->command_seq, 1U);
  EXPECT_FALSE(completions_.try_pop().has_value());

  start();  // the restart: a new handshake; the fault stays until the operator clears it
  EXPECT_TRUE(request(1, 0).values.is_zero());
  sched_.clear_fault();
  EXPECT_DOUBLE_EQ(request(2, 1).values.dx, 0.2);  // the held command, not 3
  EXPECT_DOUBLE_EQ(request(3, 2).values.dx, 0.3);
  (void)request(4, 3);
  EXPECT_EQ(completions_.try_pop()->command_seq, 2U);
  EXPECT_EQ(completions_.try_pop()->command_seq, 3U);
  EXPECT_FALSE(completions_.try_pop().has_value());
  EXPECT_EQ(status_.read().sessions, 2U);
}

TEST_F(AlterSchedulerStep, AbortThatConfirmsTheLastReplyCompletesIt) {
  start();
  push(1, {0.1, 0, 0, 0, 0, 0});
  (void)request(1, 0);
  vals_.send(val::Abort{val::AbortCode::kProgramStopped, 1, 1});
  ASSERT_EQ(sched_.step(kWait), StepResult::kHandled);
  EXPECT_EQ(completions_.try_pop()->command_seq, 1U);
}

TEST_F(AlterSchedulerStep, NoAlterEndsTheSessionWithoutAFault) {
  start();
  (void)request(1, 0);
  vals_.send(val::NoAlter{1});
  ASSERT_EQ(sched_.step(kWait), StepResult::kHandled);
  EXPECT_EQ(status_.read().state, LinkState::kEnded);
  EXPECT_FALSE(sched_.fault());
}

TEST_F(AlterSchedulerStep, NonCumulativeRepliesCarryTheTotalOffset) {
  start({val::AlterFrame::kWorld, val::Accumulation::kNonCumulative});
  push(1, {0.4, 0, 0, 0, 0, 0});
  push(2, {0.4, 0.1, 0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(request(1, 0).values.dx, 0.4);
  const PathReply r2 = request(2, 1);
  EXPECT_DOUBLE_EQ(r2.values.dx, 0.8);
  EXPECT_DOUBLE_EQ(r2.values.dy, 0.1);
  EXPECT_DOUBLE_EQ(request(3, 2).values.dx, 0.8);  // nothing pending: hold the offset
}

TEST_F(AlterSchedulerStep, SilenceIsDetectedAfterTheTimeoutAndRaisesTheFault) {
  start();
  (void)request(1, 0);
  StepResult r = StepResult::kIdle;
  int steps = 0;
  while (r != StepResult::kSilence && steps++ < 10) r = sched_.step(sched_.config().timing.period);
  EXPECT_EQ(r, StepResult::kSilence);
  EXPECT_LE(steps, 4);  // 2.5 periods of silence, waited in steps of one period
  EXPECT_TRUE(sched_.fault());
  EXPECT_EQ(status_.read().state, LinkState::kSilent);
  EXPECT_TRUE(has_event(LinkEventKind::kSilence));
}

TEST_F(AlterSchedulerStep, ALineBreakIsDetectedAtOnce) {
  start();
  vals_.robot_line().close();
  EXPECT_EQ(sched_.step(kWait), StepResult::kLineBroken);
  EXPECT_TRUE(sched_.fault());
  EXPECT_EQ(status_.read().state, LinkState::kLineBroken);
}

TEST_F(AlterSchedulerStep, CountsBadFramesAndBadMessagesWithoutAnswering) {
  start();
  const std::uint8_t junk[] = {0x00, 0x13, 0xFF, 0x90, 0x82,
                               0x99, 0x90, 0x83, 0x67};  // unknown type
  vals_.send_raw(junk);
  ASSERT_EQ(sched_.step(kWait), StepResult::kHandled);
  const LinkStatus s = status_.read();
  EXPECT_EQ(s.rx.garbage_bytes, 2U);
  EXPECT_EQ(s.bad_messages, 1U);
  EXPECT_TRUE(has_event(LinkEventKind::kBadMessage));
  EXPECT_EQ(request(1, 0).seq, 1);  // the link goes on
}

TEST_F(AlterSchedulerStep, TwoStalledRepliesInARowAreNearMissesThatRaiseTheFault) {
  start();
  const rt::Nanos stall = sched_.host_budget() * 6 / 10;
  sched_.stall_replies(stall, sched_.cycles_answered() + 1, 1);
  (void)request(1, 0);
  // At least a near-miss; a late one if this unprivileged thread was preempted meanwhile.
  EXPECT_EQ(sched_.monitor().near_misses() + sched_.monitor().missed(), 1U);
  EXPECT_FALSE(sched_.fault());
  sched_.stall_replies(stall, sched_.cycles_answered() + 1, 2);
  (void)request(2, 1);
  (void)request(3, 2);
  EXPECT_EQ(sched_.monitor().near_misses() + sched_.monitor().missed(), 3U);
  EXPECT_TRUE(sched_.fault());
  EXPECT_TRUE(has_event(LinkEventKind::kDeadlineFault));
}

TEST_F(AlterSchedulerStep, SendsAHostExceptionAtTheNextStep) {
  start();
  sched_.send_host_exception(val::HostExceptionReason::kOperatorStop);
  EXPECT_EQ(sched_.step(10 * rt::kNanosPerMilli), StepResult::kIdle);
  EXPECT_EQ(vals_.receive_as<val::HostException>().reason, val::HostExceptionReason::kOperatorStop);
}

TEST_F(AlterSchedulerStep, AStepAllocatesNothing) {
  start();
  for (std::uint64_t i = 1; i <= 8; ++i) push(i, {0.01 * static_cast<double>(i), 0, 0, 0, 0, 0});
  std::uint64_t allocations = 0;
  std::uint8_t last = 0;
  for (std::uint8_t seq = 1; seq <= 12; ++seq) {
    vals_.send(PathRequest{seq % 3 == 0, seq, last, 0, {}});
    const std::uint64_t before = test::thread_allocations();
    (void)sched_.step(kWait);
    allocations += test::thread_allocations() - before;
    (void)vals_.receive();
    last = seq;
  }
  EXPECT_EQ(allocations, 0U);
}

}  // namespace
}  // namespace rac::cell
