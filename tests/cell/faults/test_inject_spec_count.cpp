// Issue 14 item 4: the fault grammar's count/streak form and VAL's e-stop kind.
#include <gtest/gtest.h>

#include "rt/cell/faults/inject_spec.hpp"

namespace rac::cell {
namespace {

TEST(InjectSpecCount, ACountExpandsToThatManyConsecutiveCycles) {
  const auto spec = parse_inject_spec("alter-stall@cycle=100,count=3:20ms");
  ASSERT_EQ(spec.count, 3u);
  const auto each = expand_count(spec);
  ASSERT_EQ(each.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(each[i].cycle, 100 + i);
    EXPECT_FALSE(each[i].count);
    EXPECT_EQ(each[i].millis, 20.0);
  }
  EXPECT_EQ(each[2].text, "alter-stall@cycle=100,count=3:20ms (3 of 3)");
}

TEST(InjectSpecCount, ACountOnAStepFaultRepeatsItOnConsecutiveSteps) {
  const auto each = expand_count(parse_inject_spec("nnc-stall@insertion=2,step=5,count=2:10ms"));
  ASSERT_EQ(each.size(), 2u);
  EXPECT_EQ(each[0].step, 5u);
  EXPECT_EQ(each[1].step, 6u);
  EXPECT_EQ(each[1].insertion, 2u);
}

TEST(InjectSpecCount, WithoutACountASpecIsItself) {
  const auto each = expand_count(parse_inject_spec("drop-request@cycle=7"));
  ASSERT_EQ(each.size(), 1u);
  EXPECT_EQ(each[0].text, "drop-request@cycle=7");
}

TEST(InjectSpecCount, RefusesACountThatHasNothingToRepeatOnOrIsTooLarge) {
  EXPECT_THROW((void)parse_inject_spec("drift@insertion=2,count=2:1lb"), InjectSpecError);
  EXPECT_THROW((void)parse_inject_spec("drop-request@cycle=7,count=0"), InjectSpecError);
  EXPECT_THROW((void)parse_inject_spec("drop-request@cycle=7,count=1001"), InjectSpecError);
  EXPECT_THROW((void)parse_inject_spec("drop-request@cycle=7,count=2,count=3"), InjectSpecError);
}

TEST(InjectSpecCount, ValEStopIsACycleFault) {
  const auto spec = parse_inject_spec("val-estop@cycle=30");
  EXPECT_EQ(spec.kind, FaultKind::kValEStop);
  EXPECT_EQ(spec.cycle, 30u);
  EXPECT_EQ(to_string(spec.kind), "val-estop");
  EXPECT_THROW((void)parse_inject_spec("val-estop@insertion=1,step=2"), InjectSpecError);
}

}  // namespace
}  // namespace rac::cell
