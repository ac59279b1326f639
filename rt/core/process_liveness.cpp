#include "rt/core/process_liveness.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace rac::rt {
namespace {

std::string describe_end(const siginfo_t& info) {
  if (info.si_code == CLD_EXITED) return "exited with status " + std::to_string(info.si_status);
  return "killed by signal " + std::to_string(info.si_status) + " (" + ::strsignal(info.si_status) +
         ")";
}

// A process that is not our child: alive while /proc shows it in any state but zombie/dead.
// Reads into a stack buffer: no allocation.
bool alive_in_proc(pid_t pid) noexcept {
  char path[48];
  std::snprintf(path, sizeof path, "/proc/%d/stat", static_cast<int>(pid));
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno != ENOENT;  // no such process; any other failure judges nothing
  char buf[512];
  const ssize_t n = ::read(fd, buf, sizeof buf - 1);
  const int err = errno;
  ::close(fd);
  if (n <= 0) return n < 0 && err != ESRCH;  // ESRCH: it ended while we read
  buf[n] = '\0';
  const char* paren = std::strrchr(buf, ')');  // the command name may hold spaces and ')'
  if (paren == nullptr || paren[1] == '\0' || paren[2] == '\0') return true;
  return paren[2] != 'Z' && paren[2] != 'X';
}

}  // namespace

ProcessFate process_fate(pid_t pid) {
  siginfo_t info{};
  if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0) {
    if (info.si_pid == 0) return {};  // our child, not ended (running, sleeping or stopped)
    return {false, describe_end(info)};
  }
  // ECHILD: not our child (or already reaped).
  return alive_in_proc(pid) ? ProcessFate{} : ProcessFate{false, "gone"};
}

bool process_alive(pid_t pid) noexcept {
  if (pid <= 0) return true;  // no process named: nothing to judge by
  siginfo_t info{};
  if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0) {
    return info.si_pid == 0;
  }
  return alive_in_proc(pid);
}

ProcessFate await_process_end(pid_t pid, Nanos within) {
  // glibc 2.36's <sys/pidfd.h> lacks extern "C": the system call itself.
  const int fd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  if (fd < 0) return process_fate(pid);  // already reaped (ESRCH) or no pidfd: ask directly
  pollfd p{fd, POLLIN, 0};
  (void)::poll(&p, 1, static_cast<int>(within / kNanosPerMilli));  // readable once it ended
  ::close(fd);
  return process_fate(pid);
}

}  // namespace rac::rt
