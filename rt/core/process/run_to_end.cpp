// run_to_end() and environment_with(): the two ways most callers use a ChildProcess.
#include <poll.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "rt/core/process/child_process.hpp"

extern char** environ;

namespace rac::rt {
namespace {

using SteadyClock = std::chrono::steady_clock;

// Writes what the pipe takes now. A child that closed its stdin gets no more input: the
// write's SIGPIPE is blocked in this thread and taken back, so it cannot end the parent.
void feed(UniqueFd& in, std::string_view& input) {
  sigset_t pipe_signal, old;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old);
  const ssize_t n = ::write(in.get(), input.data(), std::min<std::size_t>(input.size(), 4096));
  const int e = errno;
  if (n < 0 && e == EPIPE) {
    const timespec now{0, 0};
    (void)sigtimedwait(&pipe_signal, nullptr, &now);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (n > 0) input.remove_prefix(static_cast<std::size_t>(n));
  if ((n < 0 && e != EINTR && e != EAGAIN) || input.empty()) in.reset();
}

// Appends what the pipe holds now; closes it at its end.
void drain(UniqueFd& from, std::string& to) {
  char chunk[4096];
  const ssize_t n = ::read(from.get(), chunk, sizeof chunk);
  if (n > 0) to.append(chunk, static_cast<std::size_t>(n));
  if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) from.reset();
}

}  // namespace

ProcessOutput run_to_end(SpawnOptions options, std::string_view input,
                         std::chrono::nanoseconds timeout) {
  options.in = Stdio::pipe();
  options.out = Stdio::pipe();
  if (options.err.kind() != Stdio::Kind::kSameAsStdout) options.err = Stdio::pipe();
  ChildProcess child(options);
  ProcessOutput result;
  if (input.empty()) child.stdin_pipe().reset();
  const auto until = SteadyClock::now() + timeout;
  while (child.stdout_pipe() || child.stderr_pipe()) {
    pollfd p[3] = {{child.stdin_pipe().get(), POLLOUT, 0},
                   {child.stdout_pipe().get(), POLLIN, 0},
                   {child.stderr_pipe().get(), POLLIN, 0}};  // -1 entries are skipped
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(until - SteadyClock::now()).count();
    if (left <= 0 || (::poll(p, 3, static_cast<int>(left)) < 0 && errno != EINTR)) break;
    if (p[0].revents != 0) feed(child.stdin_pipe(), input);
    if (p[1].revents != 0) drain(child.stdout_pipe(), result.out);
    if (p[2].revents != 0) drain(child.stderr_pipe(), result.err);
  }
  const auto status =
      child.wait_for(std::max(until - SteadyClock::now(), SteadyClock::duration::zero()));
  if (!status) {
    (void)child.stop(std::chrono::nanoseconds::zero());
    throw ProcessError(child.program() + " did not end in " +
                           std::to_string(std::chrono::duration<double>(timeout).count()) + " s",
                       ETIMEDOUT);
  }
  result.status = *status;
  return result;
}

std::vector<std::string> environment_with(const std::vector<std::string>& set) {
  std::vector<std::string> env = set;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view entry(*e);
    const auto name = entry.substr(0, entry.find('=') + 1);
    bool replaced = false;
    for (const auto& s : set) replaced = replaced || s.starts_with(name);
    if (!replaced) env.emplace_back(entry);
  }
  return env;
}

}  // namespace rac::rt
