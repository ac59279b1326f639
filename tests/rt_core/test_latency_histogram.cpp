#include <gtest/gtest.h>

#include "rt/core/latency_histogram.hpp"

using rac::rt::LatencyHistogram;
using rac::rt::kNanosPerMicro;

TEST(LatencyHistogram, BucketsAreOneMicrosecondBelowOneMillisecond) {
  EXPECT_EQ(LatencyHistogram::bucket_of(0), 0);
  EXPECT_EQ(LatencyHistogram::bucket_of(999), 0);
  EXPECT_EQ(LatencyHistogram::bucket_of(1000), 1);
  EXPECT_EQ(LatencyHistogram::bucket_of(999'999), 999);
  EXPECT_EQ(LatencyHistogram::bucket_of(1'000'000), 1000);
  EXPECT_EQ(LatencyHistogram::bucket_of(1'099'999), 1000);
  EXPECT_EQ(LatencyHistogram::bucket_of(10'000'000), 1090);
  EXPECT_EQ(LatencyHistogram::bucket_of(99'999'999), 1179);
  EXPECT_EQ(LatencyHistogram::bucket_of(500'000'000), LatencyHistogram::kBuckets - 1);
  EXPECT_EQ(LatencyHistogram::bucket_of(-5), 0);
}

TEST(LatencyHistogram, UpperEdgesMatchBuckets) {
  for (int b = 0; b < LatencyHistogram::kBuckets - 1; ++b) {
    EXPECT_EQ(LatencyHistogram::bucket_of(LatencyHistogram::upper_edge(b) - 1), b) << b;
    EXPECT_EQ(LatencyHistogram::bucket_of(LatencyHistogram::upper_edge(b)), b + 1) << b;
  }
}

TEST(LatencyHistogram, PercentilesOfAKnownDistribution) {
  LatencyHistogram h;
  // 1000 samples: 990 at 10 us, 9 at 200 us, 1 at 5 ms.
  for (int i = 0; i < 990; ++i) h.record(10 * kNanosPerMicro);
  for (int i = 0; i < 9; ++i) h.record(200 * kNanosPerMicro);
  h.record(5000 * kNanosPerMicro);
  const auto s = h.summary();
  EXPECT_EQ(s.count, 1000u);
  EXPECT_DOUBLE_EQ(s.min_us, 10.0);
  EXPECT_DOUBLE_EQ(s.max_us, 5000.0);
  EXPECT_DOUBLE_EQ(s.p50_us, 11.0);   // upper edge of the 10 us bucket
  EXPECT_DOUBLE_EQ(s.p99_us, 11.0);   // rank 990 is still in the 10 us bucket
  EXPECT_DOUBLE_EQ(s.p999_us, 201.0);
  EXPECT_DOUBLE_EQ(s.max_us, 5000.0);
  EXPECT_NEAR(s.mean_us, (990 * 10 + 9 * 200 + 5000) / 1000.0, 0.01);
}

TEST(LatencyHistogram, PercentileNeverExceedsExactMax) {
  LatencyHistogram h;
  h.record(10'500);  // 10.5 us: bucket upper edge is 11 us
  const auto s = h.summary();
  EXPECT_DOUBLE_EQ(s.p50_us, 10.5);
  EXPECT_DOUBLE_EQ(s.max_us, 10.5);
}

TEST(LatencyHistogram, EmptyAndReset) {
  LatencyHistogram h;
  EXPECT_EQ(h.summary().count, 0u);
  h.record(1000);
  h.reset();
  EXPECT_EQ(h.summary().count, 0u);
  EXPECT_NE(h.summary().to_json().find("\"p999\":"), std::string::npos);
}
