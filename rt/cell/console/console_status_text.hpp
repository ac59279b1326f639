#pragma once
// (rt/cell/console/: the console layer's text, below rt/cell/app/ and rt/cell/desk/, which
// both show it.)
// The console's text of the controller's state: the `status` line (also the daemon's start-up
// line and the desk's "cell" fields), the `latency` line and the threads tokens — key=value
// pairs made from the figures the controller gives (CellController::status(), latency()).
// Any thread (the controller's figures are snapshots or atomics).
#include <string>

#include "rt/cell/controller/cell_controller.hpp"

namespace rac::cell {

/// "clock=sim profile=original kb=… learnt=… insertion=… step=… new_patterns=… sched_fifo=…
/// mlockall=… rt_fallback=… learning=ON safety=… alter_cycles=… repeated=… aborts=… threads=…"
[[nodiscard]] std::string status_line(const CellController& cell);
/// The latency summaries of the loops: sampler wake-up and work, ALTER turnaround and full
/// cycle, the deadline monitor's counts, NNC predict and retrain.
[[nodiscard]] std::string latency_line(const CellController& cell);
/// What each thread got (CPU, policy, priority; rt/core/thread_placement.hpp), rac's own and
/// the simulator's: "threads=rac-sampler:cpu0/0:fifo80,... simulator_threads=...".
[[nodiscard]] std::string threads_line(const CellController& cell);

}  // namespace rac::cell
