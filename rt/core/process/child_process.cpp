#include "rt/core/process/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <utility>

extern char** environ;

namespace rac::rt {
namespace {

using SteadyClock = std::chrono::steady_clock;

std::string failure(const std::string& what, int error_number) {
  return what + ": " + std::strerror(error_number);
}

// A descriptor of ours never sits on 0-2: a dup2 onto the child's stdio slot would then
// clobber (or, dup2-ing onto itself, keep close-on-exec on) a stream another slot needs.
UniqueFd above_stdio(UniqueFd fd, const std::string& program) {
  if (fd.get() > STDERR_FILENO) return fd;
  UniqueFd moved(::fcntl(fd.get(), F_DUPFD_CLOEXEC, STDERR_FILENO + 1));
  if (!moved) throw ProcessError(failure(program + ": fcntl(F_DUPFD_CLOEXEC)", errno), errno);
  return moved;
}

struct Pipe {
  UniqueFd read, write;
};

Pipe make_pipe(const std::string& program) {
  int ends[2];
  if (::pipe2(ends, O_CLOEXEC) != 0) throw ProcessError(failure(program + ": pipe", errno), errno);
  Pipe p{UniqueFd(ends[0]), UniqueFd(ends[1])};
  return Pipe{above_stdio(std::move(p.read), program), above_stdio(std::move(p.write), program)};
}

UniqueFd open_for_child(const std::filesystem::path& path, int flags, unsigned mode,
                        const std::string& program) {
  UniqueFd fd(::open(path.c_str(), flags | O_CLOEXEC | O_NOCTTY, static_cast<mode_t>(mode)));
  if (!fd) throw ProcessError(failure(program + ": cannot open " + path.string(), errno), errno);
  return above_stdio(std::move(fd), program);
}

// posix_spawn's C objects, destroyed on every path.
struct SpawnActions {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attributes;
  SpawnActions() {
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attributes);
  }
  ~SpawnActions() {
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
  }
  SpawnActions(const SpawnActions&) = delete;
  SpawnActions& operator=(const SpawnActions&) = delete;
};

// The child's ends of its streams, kept open (close-on-exec) until posix_spawn has run.
struct ChildEnds {
  UniqueFd fds[3];
};

// Connects the child's stream `slot` (0-2) as `how` says; the parent's end of a pipe goes
// to `parent_end`.
void connect(int slot, const Stdio& how, const std::string& program, SpawnActions& spawn,
             ChildEnds& ends, UniqueFd& parent_end) {
  int child_fd = -1;
  switch (how.kind()) {
    case Stdio::Kind::kInherit:
      return;
    case Stdio::Kind::kPipe: {
      Pipe p = make_pipe(program);
      ends.fds[slot] = std::move(slot == STDIN_FILENO ? p.read : p.write);
      parent_end = std::move(slot == STDIN_FILENO ? p.write : p.read);
      child_fd = ends.fds[slot].get();
      break;
    }
    case Stdio::Kind::kNull:
      ends.fds[slot] = open_for_child("/dev/null", O_RDWR, 0, program);
      child_fd = ends.fds[slot].get();
      break;
    case Stdio::Kind::kFile:
      ends.fds[slot] = open_for_child(how.path(), how.open_flags(), how.mode(), program);
      child_fd = ends.fds[slot].get();
      break;
    case Stdio::Kind::kTerminal:
      if (slot != STDIN_FILENO) throw ProcessError(program + ": a terminal is for stdin", EINVAL);
      posix_spawn_file_actions_addopen(&spawn.actions, slot, how.path().c_str(), O_RDWR, 0);
      return;
    case Stdio::Kind::kSameAsStdin:
      child_fd = STDIN_FILENO;
      break;
    case Stdio::Kind::kSameAsStdout:
      if (slot != STDERR_FILENO) throw ProcessError(program + ": only stderr joins stdout", EINVAL);
      child_fd = STDOUT_FILENO;
      break;
  }
  posix_spawn_file_actions_adddup2(&spawn.actions, child_fd, slot);
}

// The child starts with no signal blocked and the stop signals at their defaults, whatever
// the parent does with them (`rac run` blocks SIGTERM in every thread to wait for it).
void clean_signals(SpawnActions& spawn, SpawnOptions::Group group) {
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (const int s : {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGCHLD}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&spawn.attributes, &none);
  posix_spawnattr_setsigdefault(&spawn.attributes, &defaults);
  short flags = POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF;
  if (group == SpawnOptions::Group::kOwnGroup) {
    flags |= POSIX_SPAWN_SETPGROUP;
    posix_spawnattr_setpgroup(&spawn.attributes, 0);
  } else if (group == SpawnOptions::Group::kOwnSession) {
    flags |= POSIX_SPAWN_SETSID;
  }
  posix_spawnattr_setflags(&spawn.attributes, flags);
}

std::vector<char*> c_strings(const std::vector<std::string>& strings) {
  std::vector<char*> out;
  out.reserve(strings.size() + 1);
  for (const auto& s : strings) out.push_back(const_cast<char*>(s.c_str()));
  out.push_back(nullptr);
  return out;
}

// glibc 2.36's <sys/pidfd.h> declares pidfd_open without C linkage: the system call itself.
int open_pidfd(pid_t pid) { return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0)); }

int poll_timeout_ms(SteadyClock::time_point until) {
  const auto left = until - SteadyClock::now();
  if (left <= SteadyClock::duration::zero()) return 0;
  return static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(left).count());
}

}  // namespace

ProcessError::ProcessError(const std::string& what, int error_number)
    : std::runtime_error(what), error_number_(error_number) {}

Stdio Stdio::file(std::filesystem::path path, int open_flags, unsigned mode) {
  Stdio s(Kind::kFile);
  s.path_ = std::move(path);
  s.flags_ = open_flags;
  s.mode_ = mode;
  return s;
}
Stdio Stdio::to_file(std::filesystem::path path) {
  return file(std::move(path), O_WRONLY | O_CREAT | O_TRUNC);
}
Stdio Stdio::from_file(std::filesystem::path path) { return file(std::move(path), O_RDONLY); }
Stdio Stdio::terminal(std::filesystem::path path) {
  Stdio s(Kind::kTerminal);
  s.path_ = std::move(path);
  return s;
}

std::string ExitStatus::describe() const {
  if (signal == 0) return "exit " + std::to_string(code);
  const char* name = sigabbrev_np(signal);
  return std::string("killed by ") +
         (name != nullptr ? "SIG" + std::string(name) : std::to_string(signal));
}

ExitStatus ExitStatus::from_wait_status(int status) noexcept {
  if (WIFSIGNALED(status)) return ExitStatus{-1, WTERMSIG(status)};
  return ExitStatus{WIFEXITED(status) ? WEXITSTATUS(status) : -1, 0};
}

ChildProcess::ChildProcess(std::vector<std::string> argv)
    : ChildProcess(SpawnOptions{.argv = std::move(argv)}) {}

ChildProcess::ChildProcess(const SpawnOptions& options) {
  if (options.argv.empty()) throw ProcessError("child process: an empty argv", EINVAL);
  program_ = options.argv.front();
  SpawnActions spawn;
  ChildEnds ends;
  connect(STDIN_FILENO, options.in, program_, spawn, ends, stdin_);
  connect(STDOUT_FILENO, options.out, program_, spawn, ends, stdout_);
  connect(STDERR_FILENO, options.err, program_, spawn, ends, stderr_);
  if (!options.working_dir.empty()) {
    posix_spawn_file_actions_addchdir_np(&spawn.actions, options.working_dir.c_str());
  }
  clean_signals(spawn, options.group);
  const auto argv = c_strings(options.argv);
  const auto envp = options.env ? c_strings(*options.env) : std::vector<char*>{};
  char* const* env = options.env ? envp.data() : environ;
  const int rc = options.search_path ? ::posix_spawnp(&pid_, program_.c_str(), &spawn.actions,
                                                      &spawn.attributes, argv.data(), env)
                                     : ::posix_spawn(&pid_, program_.c_str(), &spawn.actions,
                                                     &spawn.attributes, argv.data(), env);
  if (rc != 0) {
    pid_ = -1;
    throw ProcessError(failure("cannot start " + program_, rc), rc);
  }
  own_group_ = options.group != SpawnOptions::Group::kParents;
  pidfd_.reset(open_pidfd(pid_));
  if (!pidfd_) {  // no way to wait with a deadline: end the child at once (a blocking reap)
    const int e = errno;
    (void)::kill(own_group_ ? -pid_ : pid_, SIGKILL);
    while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    throw ProcessError(failure(program_ + ": pidfd_open", e), e);
  }
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : program_(std::move(other.program_)),
      pid_(std::exchange(other.pid_, -1)),
      own_group_(other.own_group_),
      pidfd_(std::move(other.pidfd_)),
      stdin_(std::move(other.stdin_)),
      stdout_(std::move(other.stdout_)),
      stderr_(std::move(other.stderr_)),
      status_(std::exchange(other.status_, std::nullopt)) {}

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this == &other) return *this;
  if (pid_ > 0 && !status_) (void)stop();
  program_ = std::move(other.program_);
  pid_ = std::exchange(other.pid_, -1);
  own_group_ = other.own_group_;
  pidfd_ = std::move(other.pidfd_);
  stdin_ = std::move(other.stdin_);
  stdout_ = std::move(other.stdout_);
  stderr_ = std::move(other.stderr_);
  status_ = std::exchange(other.status_, std::nullopt);
  return *this;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !status_) (void)stop();
}

bool ChildProcess::signal(int sig) noexcept {
  if (pid_ <= 0 || status_) return false;
  return ::kill(own_group_ ? -pid_ : pid_, sig) == 0;
}

void ChildProcess::reaped(int wait_status) {
  status_ = ExitStatus::from_wait_status(wait_status);
  pidfd_.reset();
}

std::optional<ExitStatus> ChildProcess::try_wait() {
  if (status_ || pid_ <= 0) return status_;
  int st = 0;
  pid_t got;
  do {
    got = ::waitpid(pid_, &st, WNOHANG);
  } while (got < 0 && errno == EINTR);
  if (got < 0) throw ProcessError(failure(program_ + ": waitpid", errno), errno);
  if (got == pid_) reaped(st);
  return status_;
}

std::optional<ExitStatus> ChildProcess::wait_for(std::chrono::nanoseconds timeout) {
  const auto until = SteadyClock::now() + timeout;
  for (;;) {
    if (try_wait()) return status_;
    if (pid_ <= 0) return std::nullopt;
    pollfd p{pidfd_.get(), POLLIN, 0};
    const int ready = ::poll(&p, 1, poll_timeout_ms(until));
    if (ready < 0 && errno != EINTR) throw ProcessError(failure(program_ + ": poll", errno), errno);
    if (ready == 0 && SteadyClock::now() >= until) return try_wait();
  }
}

ExitStatus ChildProcess::wait() {
  if (pid_ <= 0) throw ProcessError("child process: nothing to wait for", ECHILD);
  while (!wait_for(std::chrono::hours(24))) {
  }
  return *status_;
}

ExitStatus ChildProcess::stop(std::chrono::nanoseconds grace) noexcept {
  if (pid_ <= 0) return ExitStatus{};
  try {
    if (!status_) {
      (void)signal(SIGTERM);
      if (!wait_for(grace)) {
        (void)signal(SIGKILL);
        (void)wait();
      }
    }
  } catch (const ProcessError&) {  // waitpid failing means the child is no longer ours
    status_ = ExitStatus{};
  }
  // Whatever the child left in its group. The group id stays taken while a member lives, so
  // this reaches only our group (ESRCH once it is empty).
  if (own_group_) (void)::kill(-pid_, SIGKILL);
  return *status_;
}

bool ChildProcess::running() { return pid_ > 0 && !try_wait(); }

}  // namespace rac::rt
