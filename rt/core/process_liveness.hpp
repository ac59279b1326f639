#pragma once
// Whether a peer process still lives, judged by the process itself and never by a timer: a
// process that is slow in real time (descheduled on a loaded machine, stopped by SIGSTOP, in a
// long fsync) is alive; one that exited or was killed is gone. This is how the simulated
// clock's waits tell "slow" from "dead" (issue #14 item 8): a wait on a live peer goes on.
//
// Thread rule: any non-real-time thread (these allocate the description and make syscalls).
#include <sys/types.h>

#include <string>

#include "rt/core/clock.hpp"

namespace rac::rt {

struct ProcessFate {
  bool alive = true;
  /// When !alive, what became of it: "exited with status 3", "killed by signal 9 (Killed)",
  /// or "gone" (not our child, no longer in /proc).
  std::string how;
};

/// Our own child is asked with waitid(WNOWAIT), which leaves it to be reaped by whoever owns
/// it; any other process through /proc/PID/stat (a zombie counts as gone).
ProcessFate process_fate(pid_t pid);

/// The same judgement, without allocating: for a real-time thread's rare check (a SimClock
/// sleeper that heard no tick for a while asks whether the clock's master still lives).
bool process_alive(pid_t pid) noexcept;

/// After a sign that the peer may be dying (its end of a line closed): waits up to `within`
/// (real time) for the process to end, woken by the end itself (a pidfd), then says what it
/// is. The wait only tells a dying process from a live one whose line broke; it never decides
/// that a live process is gone.
ProcessFate await_process_end(pid_t pid, Nanos within);

}  // namespace rac::rt
