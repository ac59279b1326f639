#pragma once
// Who may change the cell from the console, in the manner of a UR robot's local/remote control:
// at most one client holds control at a time; while one does, every other client is read-only.
//
//   control take      become the controlling client (refused while another client holds it)
//   control release   give control up (only its holder)
//   control show      "free", "client N (you)" or "client N"
//   acknowledge estop clear the operator's e-stop: only the client that HOLDS control, so an
//                     e-stop is always cleared on purpose by the one operator in charge
//
// Rules
//  - stop and estop are served to every client, controlling or not (and on the reserved
//    path): any operator must always be able to halt the cell.
//  - Read-only commands (status, the one-word queries, wrench, get, result, latency, faults,
//    kb show, jobs show, jobs queue, control, help, subscribe) are served to everyone.
//  - Every other command changes the cell (insert, campaign, reset, bias, teach, kb load/save,
//    learn, place, parts, set, inject, jobs cancel, and any command added later: the default is
//    "changes the cell"). While another client holds control it is refused with
//    "ERR not-allowed read-only: client N holds control ...", and nothing changes. While
//    nobody holds control, any client may send them (scripts that never take control keep
//    working), but an e-stop then stays until someone takes control and acknowledges it.
//  - `reset` clears every other cause whose condition is gone; never the e-stop.
//  - When the controlling client disconnects, control is free again ("EVENT control free
//    ...") and nothing else happens: the cell stays in whatever state it is, safe state
//    included; no job is started or stopped.
// The desk (rt/cell/desk) is a client that never holds control.
//
// Threads: the server thread and the desk's thread; guarded by ConsoleSession::mutex.
#include <string>

#include "io/console/command_registry.hpp"
#include "io/console/job_runner.hpp"

namespace rac::cell {

class CellController;
struct ConsoleSession;

/// Registers control take|release|show and acknowledge estop.
void add_control_commands(console::CommandRegistry& registry, CellController& cell,
                          console::JobRunner& jobs, ConsoleSession& session);

/// `spec` as registered: unchanged when read-only (the list above), else with a handler that
/// refuses a client other than the controlling one while control is held.
[[nodiscard]] console::CommandSpec gate_by_control(const console::CommandSpec& spec,
                                                   ConsoleSession& session);

/// The server's disconnect hook: frees control if `client` held it (publishing why) and forgets
/// its per-connection settings. Server thread.
void console_client_left(ConsoleSession& session, console::JobRunner& jobs,
                         console::ClientId client);

}  // namespace rac::cell
