#include "rt/cell/faults/fault_scheduler.hpp"

namespace rac::cell {

FaultSide side_of(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::kAlterStall:
    case FaultKind::kNncStall:
      return FaultSide::kHost;
    case FaultKind::kSensorFreeze:
    case FaultKind::kSaturate:
    case FaultKind::kDrift:
      return FaultSide::kSensor;
    default:
      return FaultSide::kVal;
  }
}

void FaultScheduler::check(const InjectSpec& spec, const CellFaultFacts& facts) {
  if (side_of(spec.kind) != FaultSide::kHost && !facts.refusal.empty()) {
    throw InjectSpecError(spec.text + ": " + facts.refusal);
  }
  if (spec.kind == FaultKind::kDrift && spec.insertion == 1u && !facts.insertions_run) {
    throw InjectSpecError(spec.text +
                          ": a drift before the first insertion's bias is taken in by it (there "
                          "is no earlier bias to compare with); use insertion=2 or later");
  }
  if (spec.cycle && *spec.cycle <= facts.cycles_answered) {
    throw InjectSpecError(spec.text + ": cycle " + std::to_string(*spec.cycle) + " has passed");
  }
  if (spec.kind == FaultKind::kAlterStall && facts.sim_clock) {
    // The simulated VAL does not charge the host's turnaround on the simulated clock (a
    // campaign there must not depend on the machine's load): a stall would never be late.
    throw InjectSpecError(spec.text + ": needs the real clock (--clock real)");
  }
}

void FaultScheduler::plan(const InjectSpec& spec) {
  std::lock_guard lock(mutex_);
  if (spec.kind == FaultKind::kAlterStall) {
    // One window for the whole streak; beside (never instead of) the ones planned before.
    stall_windows_.emplace_back(*spec.cycle, spec.count.value_or(1));
    return;
  }
  for (auto& one : expand_count(spec)) planned_.push_back(std::move(one));
}

std::vector<InjectSpec> FaultScheduler::take(int insertion, std::optional<int> step) {
  const auto matches = [&](const InjectSpec& f) {
    if (f.insertion != static_cast<std::uint64_t>(insertion)) return false;
    return step ? f.step == static_cast<std::uint64_t>(*step) : !f.step.has_value();
  };
  std::vector<InjectSpec> due;
  std::lock_guard lock(mutex_);
  for (auto it = planned_.begin(); it != planned_.end();) {
    if (matches(*it)) {
      due.push_back(*it);
      it = planned_.erase(it);
    } else {
      ++it;
    }
  }
  return due;
}

void FaultScheduler::begin_session(std::uint64_t answered) {
  // A new session: VAL's faults of the last one are gone (end_session).
  val_fault_cycle_.store(0);
  session_first_cycle_.store(answered + 1);
}

std::vector<InjectSpec> FaultScheduler::take_cycle_faults(std::uint64_t now) {
  // VAL's fault plan counts cycles within a session: "+K" from now.
  std::vector<InjectSpec> due;
  std::lock_guard lock(mutex_);
  for (auto it = planned_.begin(); it != planned_.end();) {
    if (!it->cycle || *it->cycle <= now) {
      ++it;
      continue;
    }
    due.push_back(*it);
    it = planned_.erase(it);
  }
  return due;
}

void FaultScheduler::val_fault_sent(const InjectSpec& spec, bool ok, std::uint64_t val_cycle,
                                    std::uint64_t acts_on) {
  session_.push_back({spec, ok ? val_cycle : 0});
  if (!ok) return;
  // Only the control thread writes it: the earliest cycle wins.
  const std::uint64_t known = val_fault_cycle_.load();
  if (known == 0 || acts_on < known) val_fault_cycle_.store(acts_on);
}

void FaultScheduler::end_session(std::optional<std::uint64_t> reached, std::uint64_t answered) {
  // VAL's fault plan counts cycles within a session: a fault planned "+K" in this session
  // would fire again at the same cycle of every later one, so the caller clears it. A fault
  // VAL reached has fired, whatever came of it (a dropped request aborts the session before
  // the host answers that cycle, so the host's count cannot tell): only the faults of cycles
  // VAL never reached are planned again.
  std::lock_guard lock(mutex_);
  for (const auto& sent : session_) {
    if (!sent.spec.cycle) continue;
    const bool fired =
        reached && sent.val_cycle != 0 ? sent.val_cycle <= *reached : *sent.spec.cycle <= answered;
    if (!fired) planned_.push_back(sent.spec);
  }
  session_.clear();
}

void FaultScheduler::sensor_fault_sent(std::string command) {
  std::lock_guard lock(mutex_);
  last_sensor_fault_ = std::move(command);
  ++sensor_sent_;  // before it can trip: the trip's record says injected
}

FaultScheduler::SensorAttribution FaultScheduler::attribute_sensor_trip() {
  std::lock_guard lock(mutex_);
  SensorAttribution a{sensor_sent_ > sensor_seen_, last_sensor_fault_};
  sensor_seen_ = sensor_sent_;
  return a;
}

bool FaultScheduler::alter_fault_injected(std::uint64_t answered) const {
  const std::uint64_t first = session_first_cycle_.load();
  const std::uint64_t val_fault = val_fault_cycle_.load();
  if (val_fault != 0 && val_fault <= answered + 1) return true;
  std::lock_guard lock(mutex_);
  for (const auto& [start, count] : stall_windows_) {
    if (start <= answered + 1 && start + count > first) return true;
  }
  return false;
}

}  // namespace rac::cell
