#pragma once
// What this machine offers a real-time controller, for `rac doctor` and the status report.
#include <string>
#include <vector>

namespace rac::rt {

struct CapabilityLine {
  std::string key;
  std::string value;
  std::string advice;  // what to change when this is a shortfall; empty when fine
};

struct Capabilities {
  bool preempt_rt = false;
  std::string isolated_cpus;  // "" when none
  bool sched_fifo_works = false;
  bool mlockall_works = false;
  int cpu_count = 0;
  std::vector<CapabilityLine> lines;  // everything, in report order
};

/// Probes the kernel, limits and privileges. Tries SCHED_FIFO on a short-lived thread and
/// mlockall (undone at once), so it reports what actually works, not what should.
Capabilities probe_capabilities();

}  // namespace rac::rt
