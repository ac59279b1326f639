// Issue 14 item 16: the motion envelope. A workspace box around the start pose (lateral,
// vertical, total rotation) is checked on every increment before it is sent, allocation-free,
// and a move that would leave it is never sent and trips its own safety cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "rt/cell/controller/alter_motion_port.hpp"
#include "rt/cell/safety/motion_envelope.hpp"
#include "tests/support/alloc_counter.hpp"

namespace rac::cell {
namespace {

Pose pose_of(double x, double y, double z, double rx = 0, double ry = 0, double rz = 0) {
  Pose p;
  p << x, y, z, rx, ry, rz;
  return p;
}

MotionEnvelope envelope_at(const Pose& start) {
  MotionEnvelope envelope(
      EnvelopeConfig{.lateral_mm = 10, .up_mm = 5, .down_mm = 25, .rotation_deg = 15});
  envelope.set_origin(start);
  return envelope;
}

TEST(MotionEnvelope, AcceptsPosesInsideTheBoxAroundTheStart) {
  const auto envelope = envelope_at(pose_of(100, -50, 300, 0, 0, 10));
  EXPECT_FALSE(envelope.check(pose_of(100, -50, 300, 0, 0, 10)));
  EXPECT_FALSE(envelope.check(pose_of(110, -60, 305, 0, 0, 10)));  // each limit exactly
  EXPECT_FALSE(envelope.check(pose_of(90, -40, 275, 5, -5, 20)));
}

TEST(MotionEnvelope, NamesEachLimitABreachingPoseBreaks) {
  const auto envelope = envelope_at(pose_of(100, -50, 300));
  const auto lateral = envelope.check(pose_of(100, -50 + 10.4, 300));
  ASSERT_TRUE(lateral);
  EXPECT_EQ(lateral->axis, EnvelopeBreach::Axis::kLateral);
  EXPECT_NEAR(lateral->excursion, 10.4, 1e-9);
  EXPECT_EQ(lateral->limit, 10);
  EXPECT_EQ(envelope.check(pose_of(100, -50, 305.1))->axis, EnvelopeBreach::Axis::kUp);
  EXPECT_EQ(envelope.check(pose_of(100, -50, 274.9))->axis, EnvelopeBreach::Axis::kDown);
  // 9, 9 and 9 deg: each well under 15 alone, 15.6 deg in total.
  const auto turn = envelope.check(pose_of(100, -50, 300, 9, 9, 9));
  ASSERT_TRUE(turn);
  EXPECT_EQ(turn->axis, EnvelopeBreach::Axis::kRotation);
  EXPECT_NEAR(turn->excursion, std::sqrt(243.0), 1e-9);
}

TEST(MotionEnvelope, RefusesANanTarget) {
  const auto envelope = envelope_at(pose_of(0, 0, 0));
  EXPECT_TRUE(envelope.check(pose_of(std::numeric_limits<double>::quiet_NaN(), 0, 0)));
  EXPECT_TRUE(envelope.check(pose_of(0, 0, 0, 0, 0, std::numeric_limits<double>::quiet_NaN())));
}

TEST(MotionEnvelope, TheCheckAllocatesNothing) {
  const auto envelope = envelope_at(pose_of(1, 2, 3));
  int breaches = 0;
  const rac::test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) {
    breaches += envelope.check(pose_of(1 + 0.04 * i, 2, 3)) ? 1 : 0;
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(breaches, 1000 - 251);  // 0.04 * 250 = 10 mm is the last pose inside
}

// The port in front of the ALTER scheduler: real channels and mailbox, no scheduler behind
// them, so a command that reaches the channel stays there to be seen.
struct PortUnderTest {
  rt::SpscChannel<MotionCommand> commands{8};
  rt::SpscChannel<MotionCompletion> completions{8};
  rt::Mailbox<LinkStatus> status{LinkStatus{}};
  Safety safety;
  AlterMotionPort port{commands,
                       completions,
                       status,
                       safety,
                       rt::real_clock(),
                       rt::kNanosPerMilli,  // nobody confirms: give up soon
                       EnvelopeConfig{.lateral_mm = 2, .up_mm = 2, .down_mm = 2, .rotation_deg = 2},
                       /*max_linear_mm=*/1.0,
                       /*max_angular_deg=*/1.0};

  std::uint64_t requests = 0;
  void val_reports(double x) {  // one more request answered, with VAL's pose at x
    LinkStatus s;
    s.state = LinkState::kActive;
    s.requests = ++requests;
    s.pose.x = x;
    status.publish(s);
  }
};

TEST(AlterMotionPortEnvelope, AMoveThatWouldLeaveTheBoxIsNeverSentAndTripsItsOwnCause) {
  PortUnderTest t;
  t.val_reports(-7);  // the last session's end: not this insertion's start
  t.port.start_envelope_here();
  t.val_reports(0);  // the session's first request: the start pose
  ASSERT_TRUE(t.port.settle_origin());
  t.val_reports(1.8);  // the arm went 1.8 mm X+ since the start
  EXPECT_FALSE(t.port.move(pose_of(0.4, 0, 0)));
  EXPECT_EQ(t.commands.size_approx(), 0u) << "the breaching move reached the ALTER channel";
  EXPECT_TRUE(t.safety.active(SafetyCause::kMotionEnvelope));
  EXPECT_EQ(t.safety.describe_active(), "motion_envelope");
  const auto breach = t.port.take_breach();
  ASSERT_TRUE(breach);
  EXPECT_EQ(breach->axis, EnvelopeBreach::Axis::kLateral);
  EXPECT_NEAR(breach->excursion, 2.2, 1e-9);
}

TEST(AlterMotionPortEnvelope, ChecksTheIncrementAsTheSchedulerWillClampIt) {
  PortUnderTest t;
  t.port.start_envelope_here();
  t.val_reports(0);
  ASSERT_TRUE(t.port.settle_origin());
  t.val_reports(0.9);
  // 5 mm asked, 1 mm sent (the clamp): 1.9 mm from the start is inside, so it goes out.
  EXPECT_FALSE(t.port.move(pose_of(5, 0, 0)));  // nobody confirms it
  EXPECT_EQ(t.commands.size_approx(), 1u);
  EXPECT_FALSE(t.safety.active(SafetyCause::kMotionEnvelope));
  EXPECT_TRUE(t.safety.active(SafetyCause::kLinkLost));
}

TEST(AlterMotionPortEnvelope, WithoutAFreshRequestTheOriginIsNotGuessed) {
  PortUnderTest t;
  t.val_reports(-7);
  t.port.start_envelope_here();  // and VAL sends nothing more
  EXPECT_FALSE(t.port.move(pose_of(0.4, 0, 0)));
  EXPECT_EQ(t.commands.size_approx(), 0u);
  EXPECT_TRUE(t.safety.active(SafetyCause::kLinkLost));
}

// A clock whose every sleep lasts `stall` (the insertion thread is not real-time: on a loaded
// machine it can wake long after it asked) and runs `during` first, as if the ALTER thread
// had worked meanwhile.
class StallingClock final : public rt::Clock {
 public:
  rt::Nanos stall = 0;
  std::function<void()> during;
  [[nodiscard]] rt::Nanos now() const noexcept override { return now_; }
  bool sleep_until(rt::Nanos deadline) noexcept override {
    if (during) during();
    now_ = std::max(deadline, now_ + stall);
    return true;
  }
  [[nodiscard]] rt::ClockKind kind() const noexcept override { return rt::ClockKind::kReal; }

 private:
  rt::Nanos now_ = 1;
};

TEST(AlterMotionPortStall, AMoveConfirmedWhileTheCallerWasStalledIsNotLost) {
  rt::SpscChannel<MotionCommand> commands{8};
  rt::SpscChannel<MotionCompletion> completions{8};
  rt::Mailbox<LinkStatus> status{LinkStatus{}};
  Safety safety;
  StallingClock clock;
  const rt::Nanos confirm_timeout = 100 * rt::kNanosPerMilli;
  AlterMotionPort port{
      commands,
      completions,
      status,
      safety,
      clock,
      confirm_timeout,
      EnvelopeConfig{.lateral_mm = 20, .up_mm = 20, .down_mm = 20, .rotation_deg = 20},
      1.0,
      1.0};
  LinkStatus s;
  s.state = LinkState::kActive;
  s.requests = 1;
  status.publish(s);
  port.start_envelope_here();
  s.requests = 2;
  status.publish(s);
  ASSERT_TRUE(port.settle_origin());
  // The caller sleeps once for 300 ms (3 confirm timeouts): meanwhile the ALTER side takes the
  // move, VAL confirms it, and 20 more requests go by.
  clock.stall = 3 * confirm_timeout;
  clock.during = [&] {
    if (auto cmd = commands.try_pop()) {
      MotionCompletion c;
      c.command_seq = cmd->seq;
      c.pose.x = 0.5;
      ASSERT_TRUE(completions.try_push(c));
      s.requests += 20;
      s.pose.x = 0.5;
      status.publish(s);
    }
  };
  const auto reached = port.move(pose_of(0.5, 0, 0));
  ASSERT_TRUE(reached) << "safety: " << safety.describe_active();
  EXPECT_DOUBLE_EQ((*reached)[0], 0.5);
  EXPECT_FALSE(safety.active(SafetyCause::kLinkLost));
}

}  // namespace
}  // namespace rac::cell
