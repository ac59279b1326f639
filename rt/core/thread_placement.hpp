#pragma once
// What each thread of a process actually got from the scheduler: the CPU it last ran on, the
// CPUs it may run on, its policy and priority. Read from /proc (and sched_getaffinity), so it
// reports the kernel's view, not what the code asked for: `rac doctor` and the daemon's status
// print it for rac's own threads and for the simulator's.
//
// Not RT: reads files and allocates. Any thread.
#include <sys/types.h>

#include <string>
#include <vector>

namespace rac::rt {

struct ThreadPlacement {
  pid_t tid = 0;
  std::string name;     // /proc/<pid>/task/<tid>/comm
  int last_cpu = -1;    // the CPU it last ran on
  std::string allowed;  // affinity as a CPU list, "0" or "0-1"
  std::string policy;   // "SCHED_FIFO", "SCHED_OTHER", ...
  int priority = 0;     // the real-time priority (0 under SCHED_OTHER)

  /// "name:cpu0/0:fifo80" — name, the CPU it last ran on / the CPUs it may use, policy and
  /// priority (one token, for status lines).
  [[nodiscard]] std::string to_token() const;
};

/// Every thread of `pid` (0: this process), in task-id order. Threads that end while they are
/// read are skipped. Empty when the process is gone.
std::vector<ThreadPlacement> read_thread_placement(pid_t pid = 0);

/// The threads of `pid` as space-free tokens joined by ',' ("" when none).
std::string placement_tokens(pid_t pid = 0);

/// A CPU set as a list ("0", "0-1", "0,2-3").
std::string cpu_list(const std::vector<int>& cpus);

}  // namespace rac::rt
