#include "rt/core/realtime_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <future>
#include <mutex>

namespace rac::rt {
namespace {

SetupStatus failed(const std::string& what, int err) {
  return {false, what + ": " + std::strerror(err)};
}

std::atomic<bool> g_fallback{false};
std::once_flag g_warned;

// Touches `bytes` of stack below the current frame so those pages are resident before the
// loop runs (with mlockall they then stay resident).
[[gnu::noinline]] void prefault_stack(std::size_t bytes) {
  constexpr std::size_t kChunk = 4096;
  unsigned char buf[kChunk];
  for (std::size_t i = 0; i < kChunk; i += 64) buf[i] = 0;
  // The asm statement makes the compiler believe buf is read, so the stores stay.
  asm volatile("" : : "r"(buf) : "memory");
  if (bytes > kChunk) prefault_stack(bytes - kChunk);
}

}  // namespace

std::string SetupReport::to_text() const {
  auto step = [](const char* what, const SetupStatus& r) {
    return std::string(what) + (r.ok ? " ok" : " failed (" + r.reason + ")");
  };
  return step("name", name) + ", " + step("affinity", affinity) + ", " +
         step("scheduler", scheduler) + ", " + step("stack prefault", prefault);
}

SetupReport configure_current_thread(const ThreadSetup& setup) {
  SetupReport report;
  const pthread_t self = pthread_self();
  if (!setup.name.empty()) {
    const std::string name = setup.name.substr(0, 15);
    if (const int rc = pthread_setname_np(self, name.c_str()); rc != 0) {
      report.name = failed("pthread_setname_np(" + name + ")", rc);
    }
  }
  if (setup.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(setup.cpu), &set);
    if (const int rc = pthread_setaffinity_np(self, sizeof set, &set); rc != 0) {
      report.affinity = failed("pthread_setaffinity_np(cpu " + std::to_string(setup.cpu) + ")", rc);
    }
  }
  if (setup.priority > 0) {
    sched_param param{};
    param.sched_priority = setup.priority;
    if (const int rc = pthread_setschedparam(self, SCHED_FIFO, &param); rc != 0) {
      report.scheduler =
          failed("pthread_setschedparam(SCHED_FIFO " + std::to_string(setup.priority) + ")", rc);
      note_rt_fallback(setup.name + ": " + report.scheduler.reason);
    }
  }
  if (setup.stack_prefault > 0) prefault_stack(setup.stack_prefault);
  return report;
}

SetupStatus lock_memory() {
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int err = errno;
    return failed("mlockall", err);
  }
  return {};
}

void note_rt_fallback(const std::string& reason) {
  g_fallback.store(true, std::memory_order_release);
  std::call_once(g_warned, [&] {
    std::fprintf(stderr,
                 "warning: real-time scheduling unavailable (%s); running under normal "
                 "scheduling (see 'rac doctor')\n",
                 reason.c_str());
  });
}

bool rt_fallback_active() noexcept { return g_fallback.load(std::memory_order_acquire); }

void RtThread::start(ThreadSetup setup, std::function<void()> body) {
  std::promise<SetupReport> ready;
  auto report = ready.get_future();
  // The promise moves into the thread, so it outlives set_value() whatever this thread does.
  thread_ = std::thread([setup = std::move(setup), body = std::move(body),
                         ready = std::move(ready)]() mutable {
    ready.set_value(configure_current_thread(setup));
    body();
  });
  report_ = report.get();
}

void RtThread::join() {
  if (thread_.joinable()) thread_.join();
}

}  // namespace rac::rt
