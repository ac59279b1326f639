#include "rt/cell/safety/safety.hpp"

#include "rt/cell/safety/safety_table.hpp"

namespace rac::cell {

std::string_view to_string(SafetyCause cause) noexcept {
  return cause < SafetyCause::kCount ? row(cause).name : std::string_view("unknown");
}

void Safety::trip(SafetyCause cause, rt::Nanos time, double value) noexcept {
  Record& r = records_[static_cast<std::size_t>(cause)];
  r.count.fetch_add(1, std::memory_order_relaxed);
  bool expected = false;
  if (r.active.compare_exchange_strong(expected, true, std::memory_order_acq_rel)) {
    // First trip since the last reset: its time and value are what the report names.
    r.first_time.store(time, std::memory_order_relaxed);
    r.value.store(value, std::memory_order_relaxed);
  }
  active_mask_.fetch_or(1u << static_cast<unsigned>(cause), std::memory_order_acq_rel);
}

bool Safety::active(SafetyCause cause) const noexcept {
  return (active_mask() & (1u << static_cast<unsigned>(cause))) != 0;
}

Safety::ResetResult Safety::reset(const CauseCheck& gone) {
  ResetResult result;
  for (int i = 0; i < kSafetyCauseCount; ++i) {
    const auto cause = static_cast<SafetyCause>(i);
    if (!active(cause)) continue;
    if (gone(cause)) {
      // Mask first, record second: a trip racing with this reset then leaves the mask bit set
      // (motion stays blocked) rather than a record nobody sees.
      active_mask_.fetch_and(~(1u << static_cast<unsigned>(i)), std::memory_order_acq_rel);
      // No first trip yet: a reader that sees the next activation before its time is
      // written sees 0, not this one's time.
      records_[static_cast<std::size_t>(i)].first_time.store(0, std::memory_order_relaxed);
      records_[static_cast<std::size_t>(i)].active.store(false, std::memory_order_release);
      result.cleared.push_back(cause);
    } else {
      result.still_active.push_back(cause);
    }
  }
  return result;
}

std::array<SafetyEvent, kSafetyCauseCount> Safety::snapshot() const noexcept {
  std::array<SafetyEvent, kSafetyCauseCount> out{};
  for (int i = 0; i < kSafetyCauseCount; ++i) {
    const Record& r = records_[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)] = {
        static_cast<SafetyCause>(i), r.active.load(std::memory_order_acquire),
        r.first_time.load(std::memory_order_relaxed), r.value.load(std::memory_order_relaxed),
        r.count.load(std::memory_order_relaxed)};
  }
  return out;
}

std::string Safety::describe_active() const {
  std::string out;
  for (int i = 0; i < kSafetyCauseCount; ++i) {
    const auto cause = static_cast<SafetyCause>(i);
    if (!active(cause)) continue;
    if (!out.empty()) out += ",";
    out += to_string(cause);
  }
  return out.empty() ? "none" : out;
}

}  // namespace rac::cell
