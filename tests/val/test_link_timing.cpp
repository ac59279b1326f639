// The timing model: wire time per byte and the host budget at default settings.
#include <gtest/gtest.h>

#include "io/val/link_timing.hpp"

namespace rac::val {
namespace {

TEST(LinkTiming, AByteIsTenBitsOnTheLine) {
  EXPECT_EQ((LinkTiming{kDefaultPeriod, 38400}.byte_time()), 260416);  // 0.26 ms
  EXPECT_EQ((LinkTiming{kDefaultPeriod, 19200}.byte_time()), 520833);  // 0.52 ms
  EXPECT_EQ((LinkTiming{kDefaultPeriod, 9600}.byte_time()), 1041666);  // 1.04 ms
  EXPECT_EQ((LinkTiming{kDefaultPeriod, 0}.wire_time(100)), 0);
}

TEST(LinkTiming, DefaultHostBudgetIsPeriodMinusBothWireTimes) {
  const LinkTiming t;
  // 28 ms - 46 bytes x 10 bits / 38400 baud = 28 - 11.979 = 16.021 ms
  EXPECT_EQ(t.nominal_host_budget(), 28'000'000 - 46LL * 10 * 1'000'000'000 / 38400);
  EXPECT_NEAR(rt::to_millis(t.nominal_host_budget()), 16.021, 0.001);
  EXPECT_NE(t.describe().find("host budget 16.021 ms"), std::string::npos) << t.describe();
}

TEST(LinkTiming, StressSettingsLeaveMostOfTheShortPeriod) {
  const LinkTiming t{2 * rt::kNanosPerMilli, 460800};
  EXPECT_NEAR(rt::to_millis(t.nominal_host_budget()), 2.0 - 46 * 10 / 460.8, 1e-3);
}

}  // namespace
}  // namespace rac::val
