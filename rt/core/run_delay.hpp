#pragma once
// How long the calling thread has waited to run: the kernel's run_delay (the second field of
// /proc/<pid>/task/<tid>/schedstat, the total time the thread was runnable but not on a CPU).
// The difference across a blocking call is how late the thread woke after what woke it: a
// simulated device uses it to tell its own lateness from its partner's (a reply that was
// ready while the device waited for a CPU is not late by the time the device got round to it).
//
// Threads: construct and read on the thread measured. read() is one pread(2) of a proc file:
// not for a hard real-time loop, fine for a simulator. Without schedstat support it reads 0.
#include "rt/core/clock.hpp"

namespace rac::rt {

class RunDelayProbe {
 public:
  RunDelayProbe();  ///< for the calling thread
  RunDelayProbe(const RunDelayProbe&) = delete;
  RunDelayProbe& operator=(const RunDelayProbe&) = delete;
  ~RunDelayProbe();

  /// Total run delay of the thread so far [ns]; 0 when the kernel does not report it.
  [[nodiscard]] Nanos read() const noexcept;
  [[nodiscard]] bool available() const noexcept { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace rac::rt
