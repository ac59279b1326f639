#pragma once
// The cell's event log: every line people read (start-up, planned faults, link counters, each
// fault's detail) in order, and the faults as records (report.json's "faults"). A line goes to
// spdlog, to the sink (the console's EVENT broadcast) and to the live view's observer.
//
// A record made without an insertion is given the one that ran at its time on the cell's
// clock: the control thread opens and closes each insertion's span here.
//
// Threads: any thread but a real-time one (it locks and allocates). The sink and the observer
// are called outside the lock, on the thread that logs.
#include <array>
#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "rt/cell/events/cell_observer.hpp"
#include "rt/cell/report/fault_record.hpp"
#include "rt/core/clock.hpp"

namespace rac::cell {

class EventLog {
 public:
  using Sink = std::function<void(const std::string&)>;
  /// Not RT: makes spdlog's default logger now, before any of the cell's threads logs.
  explicit EventLog(rt::Clock& clock);

  void log(const std::string& line);
  /// Keeps the record (an unset insertion: the one running at its time) and logs its detail.
  void record(FaultRecord record);
  /// A fault that is not a trip or a link event, at the present time on the cell's clock.
  void record(FaultRecordKind kind, std::string cause, std::string detail, bool injected = false,
              std::optional<double> value = std::nullopt);

  /// The insertion `index` begins or ends now on the cell's clock. Control thread.
  void open_insertion(int index);
  void close_insertion();

  [[nodiscard]] std::vector<std::string> lines() const;
  [[nodiscard]] std::vector<FaultRecord> faults() const;
  void set_sink(Sink sink);
  /// nullptr: none. Not owned; it must outlive its registration.
  void set_observer(CellObserver* observer) noexcept { observer_.store(observer); }
  [[nodiscard]] CellObserver* observer() const noexcept {
    return observer_.load(std::memory_order_acquire);
  }

 private:
  struct InsertionSpan {
    int index = 0;  // 0: none
    rt::Nanos start = 0;
    std::optional<rt::Nanos> end;  // nullopt while it runs
  };
  /// The insertion that ran at `time` (nullopt: none). mutex_ held.
  [[nodiscard]] std::optional<int> insertion_at(rt::Nanos time) const;

  rt::Clock& clock_;
  mutable std::mutex mutex_;  // loggers and readers (never a real-time thread)
  std::vector<std::string> lines_;
  std::vector<FaultRecord> faults_;
  std::array<InsertionSpan, 2> spans_{};  // the last insertion and the one before
  Sink sink_;
  std::atomic<CellObserver*> observer_{nullptr};
};

}  // namespace rac::cell
