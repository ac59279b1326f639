// The console's one-word queries and the wrench reply (rt/cell/app/console_queries.hpp), as
// pure functions: every documented word, the severity order, and the unit conversion.
#include <gtest/gtest.h>

#include "rt/cell/app/console_queries.hpp"
#include "rt/cell/safety/safety.hpp"

namespace rac::cell {
namespace {

std::uint32_t mask_of(std::initializer_list<SafetyCause> causes) {
  std::uint32_t mask = 0;
  for (auto c : causes) mask |= 1u << static_cast<unsigned>(c);
  return mask;
}

TEST(ConsoleQueries, SafetyStatusNamesEachCauseByItsDocumentedWord) {
  using C = SafetyCause;
  EXPECT_EQ(safety_status(0), "NORMAL");
  EXPECT_EQ(safety_status(mask_of({C::kOperatorStop})), "OPERATOR_STOP");
  EXPECT_EQ(safety_status(mask_of({C::kForceLimit})), "PROTECTIVE_STOP");
  EXPECT_EQ(safety_status(mask_of({C::kMotionEnvelope})), "PROTECTIVE_STOP");
  for (C fault : {C::kSensorFault, C::kAlterAbort, C::kAlterNearMisses, C::kLinkLost,
                  C::kKnowledgeBaseError}) {
    EXPECT_EQ(safety_status(mask_of({fault})), "FAULT") << to_string(fault);
  }
  EXPECT_EQ(safety_status(mask_of({C::kValEStop})), "VAL_EMERGENCY_STOP");
  EXPECT_EQ(safety_status(mask_of({C::kEmergencyStop})), "EMERGENCY_STOP");
}

TEST(ConsoleQueries, SafetyStatusNamesTheMostSevereOfSeveralCauses) {
  using C = SafetyCause;
  EXPECT_EQ(safety_status(mask_of({C::kOperatorStop, C::kForceLimit})), "PROTECTIVE_STOP");
  EXPECT_EQ(safety_status(mask_of({C::kForceLimit, C::kSensorFault})), "FAULT");
  EXPECT_EQ(safety_status(mask_of({C::kSensorFault, C::kValEStop})), "VAL_EMERGENCY_STOP");
  EXPECT_EQ(safety_status(mask_of({C::kValEStop, C::kEmergencyStop, C::kOperatorStop})),
            "EMERGENCY_STOP");
  EXPECT_EQ(safety_status(1u << 30), "FAULT");  // a cause added later is never NORMAL
}

TEST(ConsoleQueries, RobotModeSaysWhetherAJobMovesTheArm) {
  EXPECT_EQ(robot_mode(""), "IDLE");
  EXPECT_EQ(robot_mode("insert"), "RUNNING");
  EXPECT_EQ(robot_mode("campaign"), "RUNNING");
  for (const char* other : {"bias", "teach", "kb", "reset"}) EXPECT_EQ(robot_mode(other), "BUSY");
}

TEST(ConsoleQueries, TheWrenchIsShownInLbOrConvertedToSi) {
  WrenchSample s;
  s.w = {1.0, -2.0, 10.0, 4.0, 5.0, -8.851};
  s.flags = sample_flag::kNearSaturation | sample_flag::kNewData;
  s.seq = 4242;
  s.t = 1'500'000'000;
  EXPECT_EQ(format_wrench(s, DisplayUnits::kImperial),
            "fx=1.000 fy=-2.000 fz=10.000 mx=4.000 my=5.000 mz=-8.851 force_unit=lb "
            "moment_unit=lb_in flags=0x82 seq=4242 t=1.5000 flag_words=" +
                describe_sample_flags(s.flags));
  // 1 lb = 4.44822 N; 1 lb in = 0.112985 N m.
  EXPECT_EQ(format_wrench(s, DisplayUnits::kSi),
            "fx=4.448 fy=-8.896 fz=44.482 mx=0.452 my=0.565 mz=-1.000 force_unit=N "
            "moment_unit=N_m flags=0x82 seq=4242 t=1.5000 flag_words=" +
                describe_sample_flags(s.flags));
}

}  // namespace
}  // namespace rac::cell
