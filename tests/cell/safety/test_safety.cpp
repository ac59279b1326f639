#include <gtest/gtest.h>

#include <thread>

#include "rt/cell/safety/safety.hpp"

using rac::cell::Safety;
using rac::cell::SafetyCause;

TEST(Safety, AnyCauseBlocksMotionAndKeepsTheFirstTrip) {
  Safety s;
  EXPECT_TRUE(s.motion_allowed());
  s.trip(SafetyCause::kForceLimit, 100, 15.5);
  s.trip(SafetyCause::kForceLimit, 200, 18.0);
  EXPECT_FALSE(s.motion_allowed());
  const auto snap = s.snapshot()[static_cast<std::size_t>(SafetyCause::kForceLimit)];
  EXPECT_TRUE(snap.active);
  EXPECT_EQ(snap.first_time, 100);
  EXPECT_DOUBLE_EQ(snap.value, 15.5);
  EXPECT_EQ(snap.count, 2u);
  EXPECT_EQ(s.describe_active(), "force_limit");
}

TEST(Safety, ResetClearsOnlyCausesWhoseConditionIsGone) {
  Safety s;
  s.trip(SafetyCause::kForceLimit, 1);
  s.trip(SafetyCause::kAlterAbort, 2, 1);
  const auto r = s.reset([](SafetyCause c) { return c == SafetyCause::kAlterAbort; });
  ASSERT_EQ(r.cleared.size(), 1u);
  EXPECT_EQ(r.cleared[0], SafetyCause::kAlterAbort);
  ASSERT_EQ(r.still_active.size(), 1u);
  EXPECT_FALSE(s.motion_allowed());
  EXPECT_EQ(s.describe_active(), "force_limit");
  s.reset([](SafetyCause) { return true; });
  EXPECT_TRUE(s.motion_allowed());
  EXPECT_EQ(s.describe_active(), "none");
}

TEST(Safety, TripsFromSeveralThreadsAreAllSeen) {
  Safety s;
  std::thread a([&] {
    for (int i = 0; i < 10000; ++i) s.trip(SafetyCause::kSensorFault, i);
  });
  std::thread b([&] {
    for (int i = 0; i < 10000; ++i) s.trip(SafetyCause::kLinkLost, i);
  });
  a.join();
  b.join();
  EXPECT_TRUE(s.active(SafetyCause::kSensorFault));
  EXPECT_TRUE(s.active(SafetyCause::kLinkLost));
  EXPECT_EQ(s.snapshot()[static_cast<std::size_t>(SafetyCause::kSensorFault)].count, 10000u);
}
