#include "rt/core/latency_histogram.hpp"

#include <algorithm>
#include <cstdio>

namespace rac::rt {

int LatencyHistogram::bucket_of(Nanos v) noexcept {
  if (v < 0) v = 0;
  const Nanos us = v / kNanosPerMicro;
  if (us < 1000) return static_cast<int>(us);
  if (us < 10'000) return kFineBuckets + static_cast<int>((us - 1000) / 100);
  if (us < 100'000) return kFineBuckets + kMediumBuckets + static_cast<int>((us - 10'000) / 1000);
  return kBuckets - 1;
}

Nanos LatencyHistogram::upper_edge(int b) noexcept {
  if (b < kFineBuckets) return Nanos{b + 1} * kNanosPerMicro;
  b -= kFineBuckets;
  if (b < kMediumBuckets) return (1000 + Nanos{b + 1} * 100) * kNanosPerMicro;
  b -= kMediumBuckets;
  if (b < kCoarseBuckets) return (10'000 + Nanos{b + 1} * 1000) * kNanosPerMicro;
  return INT64_MAX;
}

void LatencyHistogram::record(Nanos value) noexcept {
  if (value < 0) value = 0;
  bump(buckets_[static_cast<std::size_t>(bucket_of(value))]);
  bump(sum_, static_cast<std::uint64_t>(value));
  if (value < min_.load(std::memory_order_relaxed)) min_.store(value, std::memory_order_relaxed);
  if (value > max_.load(std::memory_order_relaxed)) max_.store(value, std::memory_order_relaxed);
}

void LatencyHistogram::reset() noexcept {
  for (auto& b : buckets_) b.store(0, std::memory_order_relaxed);
  min_.store(INT64_MAX, std::memory_order_relaxed);
  max_.store(0, std::memory_order_relaxed);
  sum_.store(0, std::memory_order_relaxed);
}

LatencySummary LatencyHistogram::summary() const noexcept {
  std::array<std::uint64_t, kBuckets> copy{};
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < copy.size(); ++i) {
    copy[i] = buckets_[i].load(std::memory_order_relaxed);
    total += copy[i];
  }
  LatencySummary s;
  s.count = total;
  if (total == 0) return s;
  const double max_us = to_micros(max_.load(std::memory_order_relaxed));
  s.min_us = to_micros(min_.load(std::memory_order_relaxed));
  s.max_us = max_us;
  s.mean_us = to_micros(static_cast<Nanos>(sum_.load(std::memory_order_relaxed) / total));
  // The value below which a share q of the samples lie, at the bucket's upper edge, but never
  // above the exact maximum.
  auto quantile = [&](double q) {
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(total - 1)) + 1;
    std::uint64_t seen = 0;
    for (int b = 0; b < kBuckets; ++b) {
      seen += copy[static_cast<std::size_t>(b)];
      if (seen >= rank) return std::min(to_micros(upper_edge(b)), max_us);
    }
    return max_us;
  };
  s.p50_us = quantile(0.50);
  s.p99_us = quantile(0.99);
  s.p999_us = quantile(0.999);
  s.p9999_us = quantile(0.9999);
  return s;
}

std::string LatencySummary::to_json() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "{\"count\":%llu,\"min\":%.3f,\"mean\":%.3f,\"p50\":%.3f,\"p99\":%.3f,"
                "\"p999\":%.3f,\"p9999\":%.3f,\"max\":%.3f}",
                static_cast<unsigned long long>(count), min_us, mean_us, p50_us, p99_us,
                p999_us, p9999_us, max_us);
  return buf;
}

std::string LatencySummary::to_text() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "n=%llu min=%.1f mean=%.1f p50=%.1f p99=%.1f p99.9=%.1f p99.99=%.1f max=%.1f us",
                static_cast<unsigned long long>(count), min_us, mean_us, p50_us, p99_us,
                p999_us, p9999_us, max_us);
  return buf;
}

}  // namespace rac::rt
