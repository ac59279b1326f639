#include "rt/core/process_liveness.hpp"

#include <poll.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <fstream>

namespace rac::rt {
namespace {

std::string describe_end(const siginfo_t& info) {
  if (info.si_code == CLD_EXITED) return "exited with status " + std::to_string(info.si_status);
  return "killed by signal " + std::to_string(info.si_status) + " (" + ::strsignal(info.si_status) +
         ")";
}

// A process that is not our child: alive while /proc shows it in any state but zombie/dead.
ProcessFate fate_from_proc(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return {false, "gone"};
  const auto paren = line.rfind(')');  // the command name may hold spaces and parentheses
  const char state = paren != std::string::npos && paren + 2 < line.size() ? line[paren + 2] : '?';
  if (state == 'Z' || state == 'X') return {false, "gone (a zombie)"};
  return {};
}

}  // namespace

ProcessFate process_fate(pid_t pid) {
  siginfo_t info{};
  if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0) {
    if (info.si_pid == 0) return {};  // our child, not ended (running, sleeping or stopped)
    return {false, describe_end(info)};
  }
  return fate_from_proc(pid);  // ECHILD: not our child (or already reaped)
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
