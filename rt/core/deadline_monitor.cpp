#include "rt/core/deadline_monitor.hpp"

#include <algorithm>
#include <cstdio>

namespace rac::rt {

DeadlineMonitor::DeadlineMonitor(DeadlineConfig config) noexcept : config_(config) {}

DeadlineOutcome DeadlineMonitor::record(std::uint64_t id, Nanos start, Nanos deadline,
                                        Nanos done) noexcept {
  if (clear_streaks_.exchange(false, std::memory_order_acq_rel)) near_streak_ = miss_streak_ = 0;
  const Nanos used = done - start;
  const Nanos budget = deadline - start;
  used_.record(used);
  DeadlineOutcome outcome = DeadlineOutcome::kMet;
  if (done > deadline) {
    outcome = DeadlineOutcome::kMissed;
  } else if (static_cast<double>(used) > config_.near_miss_fraction * static_cast<double>(budget)) {
    outcome = DeadlineOutcome::kNearMiss;
  }
  switch (outcome) {
    case DeadlineOutcome::kMet:
      met_.store(met_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      near_streak_ = miss_streak_ = 0;
      break;
    case DeadlineOutcome::kNearMiss:
      near_.store(near_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      ++near_streak_;
      miss_streak_ = 0;
      break;
    case DeadlineOutcome::kMissed:
      missed_.store(missed_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
      ++near_streak_;  // a miss is at least as bad as a near-miss for the streak
      ++miss_streak_;
      break;
  }
  if (near_streak_ >= config_.near_miss_streak_fault || miss_streak_ >= config_.miss_streak_fault) {
    raise_fault();
  }
  remember_if_worst({id, start, used, budget});
  return outcome;
}

void DeadlineMonitor::remember_if_worst(const DeadlineRecord& r) noexcept {
  // Rank by the share of the budget used, so events with different budgets compare fairly.
  auto share = [](const DeadlineRecord& x) {
    return x.budget > 0 ? static_cast<double>(x.used) / static_cast<double>(x.budget) : 0.0;
  };
  if (r.used <= 0 || share(r) <= share(worst_.back())) return;
  worst_.back() = r;
  std::sort(worst_.begin(), worst_.end(),
            [&](const DeadlineRecord& a, const DeadlineRecord& b) { return share(a) > share(b); });
  worst_box_.publish(worst_);
}

void DeadlineMonitor::clear_fault() noexcept {
  clear_streaks_.store(true, std::memory_order_release);
  fault_.store(false, std::memory_order_release);
}

std::string DeadlineMonitor::to_json() {
  std::string out = "{\"met\":" + std::to_string(met()) +
                    ",\"near_misses\":" + std::to_string(near_misses()) +
                    ",\"missed\":" + std::to_string(missed()) +
                    ",\"fault\":" + (fault() ? "true" : "false") +
                    ",\"used_us\":" + used_.summary().to_json() + ",\"worst\":[";
  bool first = true;
  for (const auto& w : worst()) {
    if (w.used <= 0) continue;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s{\"id\":%llu,\"start_s\":%.6f,\"used_us\":%.1f,\"budget_us\":%.1f}",
                  first ? "" : ",", static_cast<unsigned long long>(w.id), to_seconds(w.start),
                  to_micros(w.used), to_micros(w.budget));
    out += buf;
    first = false;
  }
  return out + "]}";
}

}  // namespace rac::rt
