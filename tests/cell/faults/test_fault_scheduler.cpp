// The fault scheduler on its own (rt/cell/faults/fault_scheduler.hpp): each planned fault is
// released exactly once, at its step, insertion or session; a cycle fault VAL did not reach is
// planned again, one it reached is not; each injected sensor fault explains one trip. The end-to-
// end versions of these rules are tests/cell/faults/test_faults_once.cpp (processes, slow).
#include <gtest/gtest.h>

#include "rt/cell/faults/fault_scheduler.hpp"

namespace rac::cell {
namespace {

CellFaultFacts simulated_cell() { return {"", true, false, 0}; }

void plan(FaultScheduler& s, std::initializer_list<const char*> specs) {
  for (const char* text : specs) {
    const InjectSpec spec = parse_inject_spec(text);
    FaultScheduler::check(spec, simulated_cell());
    s.plan(spec);
  }
}

std::string message_of(const InjectSpec& spec, const CellFaultFacts& facts) {
  try {
    FaultScheduler::check(spec, facts);
  } catch (const InjectSpecError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultScheduler, AStepFaultIsReleasedAtItsStepAndOnlyOnce) {
  FaultScheduler s;
  plan(s, {"sensor-freeze@insertion=2,step=3:50ms"});
  EXPECT_TRUE(s.take(1, 3).empty());             // another insertion
  EXPECT_TRUE(s.take(2, 2).empty());             // another step
  EXPECT_TRUE(s.take(2, std::nullopt).empty());  // not an insertion-wide fault
  const auto due = s.take(2, 3);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].kind, FaultKind::kSensorFreeze);
  EXPECT_TRUE(s.take(2, 3).empty());  // fired: never again
}

TEST(FaultScheduler, TwoSpecsOfOneKindBothFireAndAStreakFiresOnEachOfItsSteps) {
  FaultScheduler s;
  plan(s, {"nnc-stall@insertion=1,step=2:5ms", "nnc-stall@insertion=1,step=2:7ms",
           "saturate@insertion=1,step=4,count=3:fz"});
  EXPECT_EQ(s.take(1, 2).size(), 2u);  // neither replaced the other
  for (int step = 4; step <= 6; ++step) EXPECT_EQ(s.take(1, step).size(), 1u) << step;
  EXPECT_TRUE(s.take(1, 7).empty());
}

TEST(FaultScheduler, ADriftIsReleasedAtTheStartOfItsInsertion) {
  FaultScheduler s;
  plan(s, {"drift@insertion=2:1.5lb"});
  EXPECT_TRUE(s.take(2, 1).empty());
  EXPECT_EQ(s.take(2, std::nullopt).size(), 1u);
  EXPECT_TRUE(s.take(2, std::nullopt).empty());
}

TEST(FaultScheduler, ACycleFaultVALReachedIsNotPlannedAgainForTheNextSession) {
  FaultScheduler s;
  plan(s, {"drop-request@cycle=100"});
  s.begin_session(0);
  const auto due = s.take_cycle_faults(0);
  ASSERT_EQ(due.size(), 1u);
  s.val_fault_sent(due[0], true, 100, 100);
  EXPECT_TRUE(s.session_has_val_faults());
  s.end_session(100, 99);  // VAL ran cycle 100 (it dropped it: the host never answered it)
  EXPECT_FALSE(s.session_has_val_faults());
  s.begin_session(99);
  EXPECT_TRUE(s.take_cycle_faults(99).empty());
}

TEST(FaultScheduler, ACycleFaultVALDidNotReachIsPlannedAgainOnce) {
  FaultScheduler s;
  plan(s, {"frame-corrupt@cycle=300"});
  s.begin_session(0);
  auto due = s.take_cycle_faults(0);
  ASSERT_EQ(due.size(), 1u);
  s.val_fault_sent(due[0], true, 300, 300);
  s.end_session(120, 120);  // the session ended at VAL's cycle 120
  s.begin_session(120);
  due = s.take_cycle_faults(120);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_TRUE(s.take_cycle_faults(120).empty());
}

TEST(FaultScheduler, ACycleFaultWhoseCycleHasPassedIsNotReleased) {
  FaultScheduler s;
  plan(s, {"garbage@cycle=10"});
  EXPECT_TRUE(s.take_cycle_faults(10).empty());  // cycle 10 answered already
}

TEST(FaultScheduler, EachInjectedSensorFaultExplainsOneTrip) {
  FaultScheduler s;
  EXPECT_FALSE(s.attribute_sensor_trip().injected);
  s.sensor_fault_sent("SENSOR FREEZE 50.000");
  const auto first = s.attribute_sensor_trip();
  EXPECT_TRUE(first.injected);
  EXPECT_EQ(first.by, "SENSOR FREEZE 50.000");
  EXPECT_FALSE(s.attribute_sensor_trip().injected);  // a second trip is the sensor's own
}

TEST(FaultScheduler, AnAlterSideFaultFollowsAVALFaultOnlyFromItsCycleAndInItsSession) {
  FaultScheduler s;
  plan(s, {"val-estop@cycle=50"});
  s.begin_session(0);
  const auto due = s.take_cycle_faults(0);
  ASSERT_EQ(due.size(), 1u);
  s.val_fault_sent(due[0], true, 50, 50);
  EXPECT_FALSE(s.alter_fault_injected(40));  // not yet reached
  EXPECT_TRUE(s.alter_fault_injected(49));   // cycle 50 is the next one
  s.begin_session(60);                       // VAL's faults last one session
  EXPECT_FALSE(s.alter_fault_injected(70));
}

TEST(FaultScheduler, AStallWindowExplainsALTERFaultsOnceItHasBegun) {
  FaultScheduler s;
  const InjectSpec stall = parse_inject_spec("alter-stall@cycle=40,count=2:35ms");
  FaultScheduler::check(stall, {"", false, false, 0});
  s.plan(stall);
  s.begin_session(0);
  EXPECT_FALSE(s.alter_fault_injected(30));
  EXPECT_TRUE(s.alter_fault_injected(39));
  s.begin_session(50);  // a session after the window: not explained by it
  EXPECT_FALSE(s.alter_fault_injected(55));
}

TEST(FaultScheduler, RefusesWhatTheCellCannotSeeAndSaysWhy) {
  const CellFaultFacts hardware{"needs the simulated cell", false, true, 0};
  EXPECT_EQ(message_of(parse_inject_spec("drop-request@cycle=7"), hardware),
            "drop-request@cycle=7: needs the simulated cell");
  EXPECT_EQ(message_of(parse_inject_spec("nnc-stall@insertion=1,step=1:5ms"), hardware), "");
  EXPECT_NE(message_of(parse_inject_spec("alter-stall@cycle=40:35ms"), simulated_cell())
                .find("needs the real clock"),
            std::string::npos);
  EXPECT_NE(message_of(parse_inject_spec("drift@insertion=1:1lb"), simulated_cell())
                .find("use insertion=2 or later"),
            std::string::npos);
  EXPECT_EQ(message_of(parse_inject_spec("garbage@cycle=5"), {"", true, true, 5}),
            "garbage@cycle=5: cycle 5 has passed");
}

}  // namespace
}  // namespace rac::cell
