// Issue 15: safety as one table (rt/cell/safety/safety_table.hpp), walked row by row. For each
// cause: trip it the way its row says (the sampler cycle's evaluation, the motion port, or the
// trip call of its site), check its effect (motion refused, zero increments now or hold after the
// step), what clears it and what the report calls it. The expectations are written out here, one
// line per cause, so a change to the table is a change to this file too.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "io/val/alter_messages.hpp"
#include "rt/cell/alter/alter_scheduler.hpp"
#include "rt/cell/controller/alter_motion_port.hpp"
#include "rt/cell/safety/safety_table.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/val/scripted_val.hpp"

namespace rac::cell {
namespace {

using C = SafetyCause;

struct Expected {
  SafetyCause cause;
  const char* name;
  TripSite site;
  SafeEffect effect;
  ClearWhen clears;
  const char* result;
  const char* status;
};

// clang-format off
const Expected kExpected[] = {
  {C::kForceLimit, "force_limit", TripSite::kSamplerCycle, SafeEffect::kZeroIncrementsNow,
   ClearWhen::kForceBelowLimit, "force_limit", "PROTECTIVE_STOP"},
  {C::kSensorFault, "sensor_fault", TripSite::kSamplerCycle, SafeEffect::kZeroIncrementsNow,
   ClearWhen::kSensorHealthy, "sensor_fault", "FAULT"},
  {C::kAlterAbort, "alter_abort", TripSite::kAlterLink, SafeEffect::kZeroIncrementsNow,
   ClearWhen::kLinkHealthy, "alter_abort", "FAULT"},
  {C::kAlterNearMisses, "alter_near_misses", TripSite::kAlterLink, SafeEffect::kZeroIncrementsNow,
   ClearWhen::kLinkHealthy, "alter_near_misses", "FAULT"},
  {C::kLinkLost, "link_lost", TripSite::kMotionPort, SafeEffect::kZeroIncrementsNow,
   ClearWhen::kLineWhole, "alter_abort", "FAULT"},
  {C::kOperatorStop, "operator_stop", TripSite::kOperator, SafeEffect::kHoldAfterStep,
   ClearWhen::kOperatorReset, "stopped", "OPERATOR_STOP"},
  {C::kEmergencyStop, "estop", TripSite::kOperator, SafeEffect::kZeroIncrementsNow,
   ClearWhen::kEStopAcknowledged, "stopped", "EMERGENCY_STOP"},
  {C::kKnowledgeBaseError, "knowledge_base_error", TripSite::kInsertion,
   SafeEffect::kZeroIncrementsNow, ClearWhen::kOperatorReset, "stopped", "FAULT"},
  {C::kMotionEnvelope, "motion_envelope", TripSite::kMotionPort, SafeEffect::kZeroIncrementsNow,
   ClearWhen::kOperatorReset, "motion_envelope", "PROTECTIVE_STOP"},
  {C::kValEStop, "val_estop", TripSite::kAlterLink, SafeEffect::kZeroIncrementsNow,
   ClearWhen::kOperatorReset, "val_estop", "VAL_EMERGENCY_STOP"},
  {C::kErrorRecovery, "error_recovery", TripSite::kInsertion, SafeEffect::kZeroIncrementsNow,
   ClearWhen::kOperatorReset, "force_limit", "PROTECTIVE_STOP"},
};
// clang-format on
static_assert(std::size(kExpected) == kSafetyCauseCount, "one expectation per cause");

Pose pose_x(double x) {
  Pose p = Pose::Zero();
  p[0] = x;
  return p;
}

// The motion port in front of the ALTER scheduler: real channels and mailbox, nobody behind
// them (as in test_motion_envelope.cpp).
struct Port {
  rt::SpscChannel<MotionCommand> commands{8};
  rt::SpscChannel<MotionCompletion> completions{8};
  rt::Mailbox<LinkStatus> status{LinkStatus{}};
  AlterMotionPort port;
  std::uint64_t requests = 0;
  explicit Port(Safety& safety)
      : port(commands, completions, status, safety, rt::real_clock(), rt::kNanosPerMilli,
             EnvelopeConfig{.lateral_mm = 2, .up_mm = 2, .down_mm = 2, .rotation_deg = 2}, 1.0,
             1.0) {}
  void val_reports(double x) {
    LinkStatus s;
    s.state = LinkState::kActive;
    s.requests = ++requests;
    s.pose.x = x;
    status.publish(s);
  }
};

// Trips `cause` the way its row says. @return the time stamped.
rt::Nanos trip_as_the_row_says(Safety& safety, SafetyCause cause) {
  constexpr rt::Nanos kNow = 7 * rt::kNanosPerMilli;
  CycleFacts facts;
  switch (row(cause).tripped_by) {
    case TripSite::kSamplerCycle:
      facts.over_force_limit = cause == C::kForceLimit;
      facts.largest_component = 15.5;
      facts.sensor_fault = cause == C::kSensorFault;
      (void)evaluate_cycle(safety, facts, kNow);
      return kNow;
    case TripSite::kAlterLink:
      facts.alter_fault = true;
      facts.abort_code = cause == C::kValEStop ? static_cast<std::uint8_t>(val::AbortCode::kEStop)
                         : cause == C::kAlterAbort
                             ? static_cast<std::uint8_t>(val::AbortCode::kReplyTimeout)
                             : 0;
      facts.near_miss_streak = cause == C::kAlterNearMisses;
      (void)evaluate_cycle(safety, facts, kNow);
      return kNow;
    case TripSite::kMotionPort: {
      Port p(safety);
      p.port.start_envelope_here();
      if (cause == C::kMotionEnvelope) {
        p.val_reports(0);  // the start
        EXPECT_TRUE(p.port.settle_origin());
        p.val_reports(1.8);
        EXPECT_FALSE(p.port.move(pose_x(0.4)));  // 2.2 mm from the start: outside
      } else {
        EXPECT_FALSE(p.port.move(pose_x(0.4)));  // VAL never asked: the link is lost
      }
      EXPECT_EQ(p.commands.size_approx(), 0u) << "a refused move reached the ALTER channel";
      return safety.snapshot()[static_cast<std::size_t>(cause)].first_time;
    }
    case TripSite::kInsertion:  // the insertion procedure's own trip call (its tests run it)
    case TripSite::kOperator:   // the console's stop / estop command, on the cell's clock
      safety.trip(cause, kNow);
      return kNow;
  }
  return 0;
}

// Every reset condition holds but the one `when` names (kOperatorReset: none can fail).
ClearFacts all_but(ClearWhen when) {
  ClearFacts f{true, true, true, true, true};
  switch (when) {
    case ClearWhen::kForceBelowLimit:
      f.force_below_limit = false;
      break;
    case ClearWhen::kSensorHealthy:
      f.sensor_healthy = false;
      break;
    case ClearWhen::kLinkHealthy:
      f.link_fault_cleared = false;
      break;
    case ClearWhen::kLineWhole:
      f.line_whole = false;
      break;
    case ClearWhen::kEStopAcknowledged:
      f.estop_acknowledged = false;
      break;
    case ClearWhen::kOperatorReset:
      break;
  }
  return f;
}

class SafetyTableRow : public ::testing::TestWithParam<Expected> {};

TEST_P(SafetyTableRow, TripsAsItsRowSaysActsClearsAndIsNamedAsTheTableSays) {
  const Expected& want = GetParam();
  const SafetyRow& r = row(want.cause);
  ASSERT_EQ(r.cause, want.cause);
  EXPECT_EQ(r.name, want.name);
  EXPECT_EQ(to_string(want.cause), want.name);
  EXPECT_EQ(r.tripped_by, want.site);
  EXPECT_EQ(r.effect, want.effect);
  EXPECT_EQ(r.cleared_when, want.clears);

  Safety safety;
  ASSERT_TRUE(safety.motion_allowed());
  const rt::Nanos when = trip_as_the_row_says(safety, want.cause);
  EXPECT_EQ(safety.active_mask(), bit(want.cause)) << "only its own cause trips";
  EXPECT_FALSE(safety.motion_allowed());
  EXPECT_GT(when, 0) << "the trip has its time";
  EXPECT_EQ(safety.describe_active(), want.name);

  // Its effect: what the sampler thread asks of the ALTER scheduler.
  const SafeStateDemand d = demand_of(safety.active_mask());
  EXPECT_EQ(d.zero_increments, want.effect == SafeEffect::kZeroIncrementsNow);
  EXPECT_EQ(d.hold_after_step, want.effect == SafeEffect::kHoldAfterStep);
  // Whatever the effect, no new move is taken while it is active.
  Port p(safety);
  p.val_reports(0);
  EXPECT_FALSE(p.port.move(pose_x(0.1)));
  EXPECT_EQ(p.commands.size_approx(), 0u);

  // What the report and the console call it.
  EXPECT_EQ(insertion_result(safety.active_mask()), want.result);
  EXPECT_EQ(to_string(safety_status_of(safety.active_mask())), want.status);
  EXPECT_FALSE(r.words.empty());

  // What clears it: not while its condition stays, the reset once it is gone.
  if (want.clears != ClearWhen::kOperatorReset) {
    const ClearFacts stays = all_but(want.clears);
    const auto kept = safety.reset([&](SafetyCause c) { return condition_gone(c, stays); });
    EXPECT_EQ(kept.still_active, std::vector<SafetyCause>{want.cause});
    EXPECT_FALSE(safety.motion_allowed());
  }
  const ClearFacts none{};  // no condition holds: only the reset alone clears
  const auto r1 = safety.reset([&](SafetyCause c) { return condition_gone(c, none); });
  EXPECT_EQ(r1.cleared.size(), want.clears == ClearWhen::kOperatorReset ? 1u : 0u);
  const ClearFacts gone{true, true, true, true, true};
  (void)safety.reset([&](SafetyCause c) { return condition_gone(c, gone); });
  EXPECT_TRUE(safety.motion_allowed());
}

INSTANTIATE_TEST_SUITE_P(EveryCause, SafetyTableRow, ::testing::ValuesIn(kExpected),
                         [](const auto& info) { return std::string(info.param.name); });

// The two effects where they act: the ALTER scheduler, given what the sampler thread sets
// from the active rows (demand_of), against a scripted VAL over a real pty pair.
class SafeEffectAtTheScheduler : public ::testing::Test {
 protected:
  static constexpr rt::Nanos kWait = 200 * rt::kNanosPerMilli;
  SafeEffectAtTheScheduler()
      : sched_({}, vals_.host_line(), rt::real_clock(), commands_, completions_, status_, nullptr) {
    vals_.send(val::AlterStart{});
    EXPECT_EQ(sched_.step(kWait), StepResult::kHandled);
    (void)vals_.receive_as<val::Ack>();
    EXPECT_TRUE(commands_.try_push({1, val::Increment{0.4, 0, 0, 0, 0, 0}}));  // the step's move
  }
  void set_from(SafetyCause cause) {  // as SamplerThread::cycle does
    const SafeStateDemand d = demand_of(bit(cause));
    sched_.set_safe_state(d.zero_increments);
    sched_.set_hold_after_step(d.hold_after_step);
  }
  val::PathReply request(std::uint8_t seq, std::uint8_t last_applied) {
    vals_.send(val::PathRequest{false, seq, last_applied, val::kStatusMoving, {}});
    EXPECT_EQ(sched_.step(kWait), StepResult::kHandled);
    return vals_.receive_as<val::PathReply>();
  }
  test::ScriptedVal vals_;
  rt::SpscChannel<MotionCommand> commands_{4};
  rt::SpscChannel<MotionCompletion> completions_{4};
  rt::Mailbox<LinkStatus> status_;
  AlterScheduler sched_;
};

TEST_F(SafeEffectAtTheScheduler, ZeroIncrementsNowKeepsTheStepsMoveBack) {
  set_from(C::kEmergencyStop);
  const val::PathReply r = request(1, 0);
  EXPECT_EQ(r.flags, val::kFlagSafeState);
  EXPECT_TRUE(r.values.is_zero());
  EXPECT_EQ(commands_.size_approx(), 1u) << "the move was sent in the safe state";
}

TEST_F(SafeEffectAtTheScheduler, HoldAfterStepSendsTheStepsMoveThenHolds) {
  set_from(C::kOperatorStop);
  const val::PathReply r1 = request(1, 0);
  EXPECT_EQ(r1.flags, val::kFlagCommand) << "the step in progress finishes";
  EXPECT_DOUBLE_EQ(r1.values.dx, 0.4);
  const val::PathReply r2 = request(2, 1);
  EXPECT_EQ(r2.flags, val::kFlagSafeState) << "then the cell holds";
  EXPECT_TRUE(r2.values.is_zero());
  const auto done = completions_.try_pop();
  ASSERT_TRUE(done);
  EXPECT_EQ(done->outcome, CompletionOutcome::kApplied);
}

TEST(SafetyTable, SeveralCausesGiveTheResultOfTheLowestRankAndTheMostSevereStatus) {
  EXPECT_EQ(insertion_result(0), "stopped");
  EXPECT_EQ(insertion_result(bit(C::kAlterNearMisses) | bit(C::kAlterAbort)), "alter_abort");
  EXPECT_EQ(insertion_result(bit(C::kAlterNearMisses) | bit(C::kLinkLost)), "alter_near_misses");
  EXPECT_EQ(insertion_result(bit(C::kForceLimit) | bit(C::kSensorFault)), "force_limit");
  EXPECT_EQ(insertion_result(bit(C::kValEStop) | bit(C::kMotionEnvelope)), "val_estop");
  EXPECT_EQ(insertion_result(bit(C::kOperatorStop) | bit(C::kLinkLost)), "alter_abort");
  EXPECT_EQ(insertion_result(bit(C::kErrorRecovery) | bit(C::kSensorFault)), "force_limit");
  EXPECT_EQ(to_string(safety_status_of(0)), "NORMAL");
  EXPECT_EQ(to_string(safety_status_of(bit(C::kOperatorStop) | bit(C::kForceLimit))),
            "PROTECTIVE_STOP");
  EXPECT_EQ(to_string(safety_status_of(1u << 30)), "FAULT") << "a cause no row knows";
}

TEST(SafetyTable, ALatchedAlterFaultTripsOncePerActivation) {
  Safety safety;
  CycleFacts facts;
  facts.alter_fault = true;
  facts.near_miss_streak = true;
  for (int i = 1; i <= 5; ++i) (void)evaluate_cycle(safety, facts, i);
  const auto e = safety.snapshot()[static_cast<std::size_t>(C::kAlterNearMisses)];
  EXPECT_EQ(e.count, 1u);
  EXPECT_EQ(e.first_time, 1);
  EXPECT_EQ(safety.active_mask(), bit(C::kAlterNearMisses)) << "not also alter_abort";
}

TEST(SafetyTable, TheCycleEvaluationAllocatesNothing) {
  Safety safety;
  std::uint64_t allocations = 0;
  for (int i = 0; i < 4096; ++i) {
    CycleFacts f;
    f.over_force_limit = (i & 1) != 0;
    f.largest_component = 15 + (i % 7);
    f.sensor_fault = (i & 2) != 0;
    f.sample_flags = static_cast<std::uint32_t>(i);
    f.alter_fault = (i & 4) != 0;
    f.abort_code = static_cast<std::uint8_t>(i % 3);
    f.near_miss_streak = (i & 8) != 0;
    const rac::test::AllocationScope scope;
    const SafeStateDemand d = evaluate_cycle(safety, f, i + 1);
    (void)insertion_result(safety.active_mask());
    (void)safety_status_of(safety.active_mask());
    allocations += scope.count();
    EXPECT_TRUE(d.zero_increments || safety.motion_allowed());
    if ((i % 64) == 63) (void)safety.reset([](SafetyCause) { return true; });
  }
  EXPECT_EQ(allocations, 0u) << "evaluate_cycle allocated on the sampler thread's path";
}

TEST(SafetyTable, TheReportSchemaNamesEveryCause) {
  std::ifstream in(rac::test::source_dir() / "docs" / "report.schema.json");
  const auto schema = nlohmann::json::parse(in);
  std::set<std::string> in_schema;
  for (const auto& n : schema.at("$defs").at("safety_cause").at("enum")) in_schema.insert(n);
  std::set<std::string> in_table;
  std::set<std::string> results;
  for (const auto& n : schema.at("$defs").at("result").at("enum")) results.insert(n);
  for (const auto& r : kSafetyTable) {
    in_table.insert(std::string(r.name));
    EXPECT_EQ(results.count(std::string(r.result)), 1u) << r.result << " is no report result";
  }
  EXPECT_EQ(in_schema, in_table);
}

TEST(SafetyTable, TheReadmeSafetyParagraphIsTheTable) {
  std::ifstream in(rac::test::source_dir() / "README.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string readme = text.str();
  const std::string begin = "<!-- safety table: readme_safety_paragraph() -->\n";
  const std::string end = "<!-- end of the safety table -->";
  const auto from = readme.find(begin);
  const auto to = readme.find(end);
  ASSERT_NE(from, std::string::npos) << "README.md lacks the marker " << begin;
  ASSERT_NE(to, std::string::npos) << "README.md lacks the marker " << end;
  EXPECT_EQ(readme.substr(from + begin.size(), to - from - begin.size()),
            readme_safety_paragraph() + "\n")
      << "README.md's safety paragraph differs from the table; it should read:\n"
      << readme_safety_paragraph();
}

}  // namespace
}  // namespace rac::cell
