#pragma once
// The fault scheduler: which planned fault fires when, each exactly once (inject_spec.hpp's
// rules), and whether a fault the cell sees follows one it injected. It decides; it sends
// nothing: the controller hands each fault it releases to its side (the host, or the scenario
// port's VAL or JR3) and tells the scheduler what came of it.
//
//  - A step fault is released before that step, an insertion-wide one (drift) at the start of
//    its insertion, a cycle fault when an ALTER session starts (VAL's fault plan counts cycles
//    within a session). A cycle fault VAL never reached in its session is planned again for
//    the next session; one it reached has fired, whatever came of it.
//  - Attribution (a fault record's `injected`, cell_controller.hpp): a sensor trip follows an
//    injected sensor freeze or saturation sent since the last sensor trip (each injection
//    explains one trip); an ALTER-side fault follows an injected VAL fault sent this session
//    that has reached its cycle, or an alter-stall window that has begun in it.
//
// Threads: check() and plan() from any thread (the console's); the rest from the control thread,
// except alter_fault_injected() and attribute_sensor_trip() (the drain thread too). One mutex.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rt/cell/faults/inject_spec.hpp"

namespace rac::cell {

/// Where a fault acts: on the host (any cell), on VAL or on the JR3 (a scenario port that can
/// inject them: the simulated cell).
enum class FaultSide : std::uint8_t { kHost, kVal, kSensor };
[[nodiscard]] FaultSide side_of(FaultKind kind) noexcept;

/// What the scheduler needs to know of the cell to accept a fault.
struct CellFaultFacts {
  std::string refusal;                // why the cell's scenario port cannot inject VAL/JR3 faults
  bool sim_clock = false;             // the cell runs on the lock-step simulated clock
  bool insertions_run = false;        // an insertion (and its bias) has run
  std::uint64_t cycles_answered = 0;  // ALTER cycles the host has answered so far
};

class FaultScheduler {
 public:
  /// Checks that the fault can be seen on this cell. @throw InjectSpecError naming why not:
  /// needs the simulated cell, needs the real clock, a cycle that has passed, a drift before
  /// the first bias.
  static void check(const InjectSpec& spec, const CellFaultFacts& facts);
  /// Plans a checked fault: a count=N spec as its N single faults; an alter-stall as its
  /// window (for attribution: the caller gives the stall itself to the ALTER scheduler).
  void plan(const InjectSpec& spec);

  /// The planned faults of `insertion` at `step` (nullopt: the insertion-wide ones), removed.
  [[nodiscard]] std::vector<InjectSpec> take(int insertion, std::optional<int> step);
  /// A session starts after `answered` cycles (VAL's faults of the last one are gone).
  void begin_session(std::uint64_t answered);
  /// The session runs, `now` cycles answered: the cycle faults still to come, removed (the
  /// caller sends each to VAL and reports it with val_fault_sent).
  [[nodiscard]] std::vector<InjectSpec> take_cycle_faults(std::uint64_t now);
  /// A VAL fault was sent (`ok`) or refused; `val_cycle`: VAL's session cycle for it (0:
  /// unknown); `acts_on`: the campaign cycle it acts on (attribution).
  void val_fault_sent(const InjectSpec& spec, bool ok, std::uint64_t val_cycle,
                      std::uint64_t acts_on);
  /// Whether VAL was sent faults this session (its plan then needs clearing).
  [[nodiscard]] bool session_has_val_faults() const noexcept { return !session_.empty(); }
  /// The session ended: `reached` is VAL's last cycle of it (nullopt if unknown), `answered`
  /// the host's count. Cycle faults VAL did not reach are planned again.
  void end_session(std::optional<std::uint64_t> reached, std::uint64_t answered);

  /// An injected sensor freeze or saturation is about to be sent as `command`.
  void sensor_fault_sent(std::string command);
  struct SensorAttribution {
    bool injected = false;
    std::string by;  // the last injected sensor fault's command ("" if none)
  };
  /// A new sensor trip: whether an injection sent since the last one explains it.
  [[nodiscard]] SensorAttribution attribute_sensor_trip();
  /// Whether an ALTER-side fault now, after `answered` cycles, follows an injected one.
  [[nodiscard]] bool alter_fault_injected(std::uint64_t answered) const;

 private:
  struct SentValFault {
    InjectSpec spec;
    std::uint64_t val_cycle = 0;  // VAL's session cycle for it (0: unknown)
  };

  mutable std::mutex mutex_;         // planned_, stall_windows_ and the sensor attribution
  std::vector<InjectSpec> planned_;  // insertion/step/cycle faults, not yet released
  std::vector<std::pair<std::uint64_t, std::uint64_t>> stall_windows_;  // first cycle, count
  std::uint64_t sensor_sent_ = 0, sensor_seen_ = 0;
  std::string last_sensor_fault_;
  std::vector<SentValFault> session_;  // sent to VAL this session (control thread)
  // The first campaign cycle an injected VAL fault sent this session acts on (0: none), and
  // the session's first cycle.
  std::atomic<std::uint64_t> val_fault_cycle_{0};
  std::atomic<std::uint64_t> session_first_cycle_{1};
};

}  // namespace rac::cell
