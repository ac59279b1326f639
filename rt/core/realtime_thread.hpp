#pragma once
// Real-time thread setup: name, CPU affinity, SCHED_FIFO priority, stack prefault, mlockall.
//
// Each step reports success or a reason built from the OS error code (pthread calls return
// their error; they do not set errno). Nothing throws: without privileges a loop still runs
// under normal scheduling, and note_rt_fallback() prints one warning per process and sets the
// flag that status reports. All of this is setup-time code: call it before the loop starts.
#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <thread>

namespace rac::rt {

struct ThreadSetup {
  std::string name;                    // up to 15 characters (pthread_setname_np's limit)
  int cpu = -1;                        // -1: leave affinity alone
  int priority = 0;                    // SCHED_FIFO priority 1..99; 0: normal scheduling
  std::size_t stack_prefault = std::size_t{64} * 1024;  // bytes of stack touched so they never page-fault
};

/// The outcome of one OS setup call: ok, or the reason it failed.
struct SetupStatus {
  bool ok = true;
  std::string reason;  // empty when ok
};

struct SetupReport {
  SetupStatus name;
  SetupStatus affinity;
  SetupStatus scheduler;
  SetupStatus prefault;
  /// True when the thread got the SCHED_FIFO priority it asked for (or asked for none).
  [[nodiscard]] bool realtime() const noexcept { return scheduler.ok; }
  /// "name ok, affinity cpu1 ok, SCHED_FIFO 80 failed: Operation not permitted, ..."
  [[nodiscard]] std::string to_text() const;
};

/// Applies `setup` to the calling thread, step by step; never throws.
SetupReport configure_current_thread(const ThreadSetup& setup);

/// mlockall(MCL_CURRENT | MCL_FUTURE), so no page of the process is ever swapped or faulted
/// in lazily during a cycle.
SetupStatus lock_memory();

/// Records that real-time scheduling could not be had. Prints one warning per process (the
/// first reason) to stderr; later calls only count. Thread safe; not RT.
void note_rt_fallback(const std::string& reason);
/// True once any thread fell back to normal scheduling.
[[nodiscard]] bool rt_fallback_active() noexcept;

/// A std::thread that configures itself before running its body. The body runs whether or
/// not the real-time setup succeeded (the fallback is reported, not fatal).
class RtThread {
 public:
  RtThread() = default;
  RtThread(const RtThread&) = delete;
  RtThread& operator=(const RtThread&) = delete;
  RtThread(RtThread&&) = delete;
  RtThread& operator=(RtThread&&) = delete;
  ~RtThread() { join(); }

  /// Starts the thread and waits until its setup is done, so report() is valid on return.
  void start(ThreadSetup setup, std::function<void()> body);
  void join();
  [[nodiscard]] const SetupReport& report() const noexcept { return report_; }
  [[nodiscard]] bool running() const noexcept { return thread_.joinable(); }

 private:
  std::thread thread_;
  SetupReport report_;
};

}  // namespace rac::rt
