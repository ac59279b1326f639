#include "rt/cell/events/event_log.hpp"

#include <spdlog/spdlog.h>

#include <utility>

namespace rac::cell {

// spdlog builds its registry and default logger on first use. Made here, on the thread that
// builds the cell, the first line of the drain or NNC worker thread cannot race their
// construction (ThreadSanitizer cannot see the uninstrumented libspdlog's own guard, and
// reported the drain thread's first log line against the registry's construction).
EventLog::EventLog(rt::Clock& clock) : clock_(clock) { (void)spdlog::default_logger_raw(); }

void EventLog::log(const std::string& line) {
  Sink sink;
  {
    std::lock_guard lock(mutex_);
    lines_.push_back(line);
    sink = sink_;
  }
  spdlog::info("{}", line);
  if (sink) sink(line);
  if (auto* o = observer()) o->on_event(line);
}

void EventLog::record(FaultRecord record) {
  {
    std::lock_guard lock(mutex_);
    if (!record.insertion) record.insertion = insertion_at(rt::from_seconds(record.time_s));
    faults_.push_back(record);
  }
  log(record.detail);
}

void EventLog::record(FaultRecordKind kind, std::string cause, std::string detail, bool injected,
                      std::optional<double> value) {
  FaultRecord r;
  r.kind = kind;
  r.time_s = rt::to_seconds(clock_.now());
  r.cause = std::move(cause);
  r.value = value;
  r.injected = injected;
  r.detail = std::move(detail);
  record(std::move(r));
}

void EventLog::open_insertion(int index) {
  std::lock_guard lock(mutex_);
  spans_[1] = spans_[0];
  spans_[0] = {index, clock_.now(), std::nullopt};
}

void EventLog::close_insertion() {
  std::lock_guard lock(mutex_);
  spans_[0].end = clock_.now();
}

std::optional<int> EventLog::insertion_at(rt::Nanos time) const {
  for (const auto& s : spans_) {
    if (s.index != 0 && time >= s.start && (!s.end || time <= *s.end)) return s.index;
  }
  return std::nullopt;
}

std::vector<std::string> EventLog::lines() const {
  std::lock_guard lock(mutex_);
  return lines_;
}

std::vector<FaultRecord> EventLog::faults() const {
  std::lock_guard lock(mutex_);
  return faults_;
}

void EventLog::set_sink(Sink sink) {
  std::lock_guard lock(mutex_);
  sink_ = std::move(sink);
}

}  // namespace rac::cell
