#include <gtest/gtest.h>

#include "rt/core/deadline_monitor.hpp"

using rac::rt::DeadlineMonitor;
using rac::rt::DeadlineOutcome;

TEST(DeadlineMonitor, ClassifiesMetNearMissAndMissed) {
  DeadlineMonitor m({0.5, 2, 2});
  EXPECT_EQ(m.record(1, 0, 100, 40), DeadlineOutcome::kMet);
  EXPECT_EQ(m.record(2, 0, 100, 60), DeadlineOutcome::kNearMiss);
  EXPECT_EQ(m.record(3, 0, 100, 101), DeadlineOutcome::kMissed);
  EXPECT_EQ(m.record(4, 0, 100, 100), DeadlineOutcome::kNearMiss);  // on time, not late
  EXPECT_EQ(m.met(), 1u);
  EXPECT_EQ(m.near_misses(), 2u);
  EXPECT_EQ(m.missed(), 1u);
}

TEST(DeadlineMonitor, OneNearMissDoesNotFaultTwoInARowDo) {
  DeadlineMonitor m({0.5, 2, 2});
  m.record(1, 0, 100, 60);
  EXPECT_FALSE(m.fault());
  m.record(2, 0, 100, 10);  // a met event breaks the streak
  m.record(3, 0, 100, 60);
  EXPECT_FALSE(m.fault());
  m.record(4, 0, 100, 70);
  EXPECT_TRUE(m.fault());
}

TEST(DeadlineMonitor, ClearFaultResetsStreaks) {
  DeadlineMonitor m({0.5, 2, 2});
  m.record(1, 0, 100, 60);
  m.record(2, 0, 100, 60);
  ASSERT_TRUE(m.fault());
  m.clear_fault();
  EXPECT_FALSE(m.fault());
  m.record(3, 0, 100, 60);  // first of a new streak
  EXPECT_FALSE(m.fault());
}

TEST(DeadlineMonitor, KeepsTheTenWorstByShareOfBudget) {
  DeadlineMonitor m;
  for (int i = 1; i <= 30; ++i) m.record(static_cast<std::uint64_t>(i), i * 1000, i * 1000 + 100, i * 1000 + i);
  const auto worst = m.worst();
  EXPECT_EQ(worst[0].id, 30u);
  EXPECT_EQ(worst[9].id, 21u);
  EXPECT_EQ(worst[0].used, 30);
  EXPECT_EQ(worst[0].budget, 100);
  EXPECT_NE(m.to_json().find("\"worst\":[{\"id\":30"), std::string::npos);
}

TEST(DeadlineMonitor, ExternalFaultIsLatched) {
  DeadlineMonitor m;
  m.raise_fault();
  m.record(1, 0, 100, 1);
  EXPECT_TRUE(m.fault());
}
