// Parsing of valsim's fault specifications.
#include <gtest/gtest.h>

#include "io/val/sim/fault_plan.hpp"
#include "io/val/val_error.hpp"

namespace rac::val {
namespace {

TEST(FaultPlan, ParsesEveryKind) {
  EXPECT_EQ(parse_fault("squeeze@12:20").kind, FaultKind::kSqueeze);
  EXPECT_EQ(parse_fault("squeeze@12:20").arg, 20);
  EXPECT_EQ(parse_fault("drop@3").cycle, 3U);
  EXPECT_EQ(parse_fault("badcheck@3").kind, FaultKind::kBadCheck);
  EXPECT_EQ(parse_fault("garbage@3").arg, 16);
  EXPECT_EQ(parse_fault("garbage@3:100").arg, 100);
  EXPECT_EQ(parse_fault("truncate@4").kind, FaultKind::kTruncate);
  EXPECT_EQ(parse_fault("oversize@5").arg, 10240);
  EXPECT_EQ(parse_fault("break@6").kind, FaultKind::kBreak);
  EXPECT_EQ(parse_fault("silent@7").kind, FaultKind::kSilent);
  EXPECT_EQ(parse_fault("joint@8").kind, FaultKind::kJoint);
  EXPECT_EQ(parse_fault("estop@9").kind, FaultKind::kEStop);
}

TEST(FaultPlan, ResolvesRelativeCycles) { EXPECT_EQ(parse_fault("drop@+3", 40).cycle, 43U); }

TEST(FaultPlan, RejectsBadSpecificationsNamingThem) {
  for (const char* bad : {"drop", "nope@3", "drop@x", "drop@0", "squeeze@3", "squeeze@3:-1",
                          "garbage@3:0", "drop@3x", "squeeze@3:1ms"}) {
    try {
      (void)parse_fault(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(FaultPlan, FindsFaultsByCycleAndSilenceFromItsCycleOn) {
  FaultPlan plan;
  plan.add(parse_fault("drop@3"));
  plan.add(parse_fault("silent@10"));
  EXPECT_NE(plan.find(FaultKind::kDrop, 3), nullptr);
  EXPECT_EQ(plan.find(FaultKind::kDrop, 4), nullptr);
  EXPECT_FALSE(plan.silent_at(9));
  EXPECT_TRUE(plan.silent_at(10));
  EXPECT_TRUE(plan.silent_at(50));
  EXPECT_EQ(to_string(plan.all()[0]), "drop@3");
}

}  // namespace
}  // namespace rac::val
