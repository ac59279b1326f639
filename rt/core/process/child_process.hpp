#pragma once
// A child process with its standard streams as owned descriptors: the one launcher that the
// product (cellsim, valsim, jr3sim, gnuplot) and the tests that run our executables use.
//
// posix_spawn (vfork-like, safe in a multi-threaded parent) does the start; every descriptor
// this file creates is close-on-exec from birth (pipe2/open with O_CLOEXEC), so a child that
// another thread starts at the same moment inherits none of them, and each one is a UniqueFd,
// so no failure path leaks one. The wait is on the child's exit itself (a pidfd, Linux >= 5.3),
// never a sleep loop. Not RT: set-up, tear-down and test code; not thread-safe per object.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "rt/core/process/unique_fd.hpp"

namespace rac::rt {

/// A child could not be started, waited for or run to its end. what() names the program and
/// the failed step with strerror(error_number()).
class ProcessError : public std::runtime_error {
 public:
  ProcessError(const std::string& what, int error_number);
  [[nodiscard]] int error_number() const noexcept { return error_number_; }

 private:
  int error_number_;
};

/// Where one standard stream of the child is connected.
class Stdio {
 public:
  enum class Kind { kInherit, kPipe, kNull, kFile, kTerminal, kSameAsStdin, kSameAsStdout };
  /// The parent's own stream (the default).
  static Stdio inherit() { return Stdio(Kind::kInherit); }
  /// A pipe; the parent's end is ChildProcess::stdin_pipe()/stdout_pipe()/stderr_pipe().
  static Stdio pipe() { return Stdio(Kind::kPipe); }
  /// /dev/null.
  static Stdio null() { return Stdio(Kind::kNull); }
  /// `path` opened by the parent with `open_flags` (O_CLOEXEC added), so a bad path fails
  /// with its own name: e.g. to_file(log) for O_WRONLY | O_CREAT | O_TRUNC.
  static Stdio file(std::filesystem::path path, int open_flags, unsigned mode = 0644);
  static Stdio to_file(std::filesystem::path path);    ///< created or truncated
  static Stdio from_file(std::filesystem::path path);  ///< read only
  /// stdin only: the terminal `path` (a pty's slave) opened read-write by the child itself,
  /// after a new session started, so it becomes the child's controlling terminal.
  static Stdio terminal(std::filesystem::path path);
  /// stdout or stderr: the same file as stdin (with terminal(): all three on the pty).
  static Stdio same_as_stdin() { return Stdio(Kind::kSameAsStdin); }
  /// stderr only: the same file as stdout (2>&1), interleaved in the order written.
  static Stdio same_as_stdout() { return Stdio(Kind::kSameAsStdout); }

  [[nodiscard]] Kind kind() const noexcept { return kind_; }
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] int open_flags() const noexcept { return flags_; }
  [[nodiscard]] unsigned mode() const noexcept { return mode_; }

 private:
  explicit Stdio(Kind kind) : kind_(kind) {}
  Kind kind_;
  std::filesystem::path path_;
  int flags_ = 0;
  unsigned mode_ = 0;
};

struct SpawnOptions {
  /// argv[0] is the program: a path, or (search_path) a name looked up in PATH.
  std::vector<std::string> argv{};
  bool search_path = false;
  /// NAME=value entries; nullopt: the parent's environment.
  std::optional<std::vector<std::string>> env{};
  Stdio in = Stdio::inherit();
  Stdio out = Stdio::inherit();
  Stdio err = Stdio::inherit();
  /// The child's working directory; empty: the parent's.
  std::filesystem::path working_dir{};
  /// kOwnGroup/kOwnSession: signals go to the child's whole process group (what it forks
  /// dies with it); kOwnSession is needed for Stdio::terminal().
  enum class Group { kParents, kOwnGroup, kOwnSession } group = Group::kParents;
};

/// How a child ended: exited with `code`, or ended by `signal`.
struct ExitStatus {
  int code = -1;   ///< the exit code; -1 when a signal ended it
  int signal = 0;  ///< the signal that ended it; 0 when it exited
  [[nodiscard]] bool exited() const noexcept { return signal == 0; }
  [[nodiscard]] bool success() const noexcept { return signal == 0 && code == 0; }
  /// The shell's $? for it: the code, or 128 + the signal.
  [[nodiscard]] int shell_code() const noexcept { return signal != 0 ? 128 + signal : code; }
  /// "exit 3" or "killed by SIGTERM".
  [[nodiscard]] std::string describe() const;
  static ExitStatus from_wait_status(int status) noexcept;
};

class ChildProcess {
 public:
  static constexpr std::chrono::seconds kDefaultGrace{3};

  /// Starts the child. @throw ProcessError naming the program (or the file) and errno when
  /// the argv is empty, a pipe or file cannot be opened, or the program cannot be executed
  /// (not found, not executable); nothing is left open or running then.
  explicit ChildProcess(const SpawnOptions& options);
  /// The program `argv[0]` (a path) with its arguments, all streams inherited.
  explicit ChildProcess(std::vector<std::string> argv);
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  /// stop(kDefaultGrace) when the child has not been reaped yet.
  ~ChildProcess();

  [[nodiscard]] pid_t pid() const noexcept { return pid_; }
  [[nodiscard]] const std::string& program() const noexcept { return program_; }
  /// The parent's end of a Stdio::pipe() stream (empty otherwise); the caller may take it
  /// (std::move) or reset it (closing stdin tells most children to end).
  [[nodiscard]] UniqueFd& stdin_pipe() noexcept { return stdin_; }
  [[nodiscard]] UniqueFd& stdout_pipe() noexcept { return stdout_; }
  [[nodiscard]] UniqueFd& stderr_pipe() noexcept { return stderr_; }

  /// Sends `sig` (to the group with kOwnGroup/kOwnSession). @return false once reaped.
  bool signal(int sig) noexcept;
  /// The exit status when the child has ended (and reaps it), nullopt while it runs.
  std::optional<ExitStatus> try_wait();
  /// Waits up to `timeout` for the exit. @return nullopt when it still runs.
  /// @throw ProcessError when waiting itself fails.
  std::optional<ExitStatus> wait_for(std::chrono::nanoseconds timeout);
  /// Waits for the exit, however long it takes.
  ExitStatus wait();
  /// SIGTERM, up to `grace` for the exit, then SIGKILL; reaped. Idempotent.
  ExitStatus stop(std::chrono::nanoseconds grace = kDefaultGrace) noexcept;
  /// True until the child has exited (reaps it when it has).
  [[nodiscard]] bool running();
  /// The exit status once reaped.
  [[nodiscard]] const std::optional<ExitStatus>& status() const noexcept { return status_; }

 private:
  void reaped(int wait_status);
  std::string program_;
  pid_t pid_ = -1;
  bool own_group_ = false;
  UniqueFd pidfd_;  // readable when the child has exited
  UniqueFd stdin_, stdout_, stderr_;
  std::optional<ExitStatus> status_;
};

/// What run_to_end() collected.
struct ProcessOutput {
  ExitStatus status;
  std::string out;  ///< stdout (and stderr with Stdio::same_as_stdout())
  std::string err;  ///< stderr
};

/// Runs a child to its end with `input` on its stdin (then closed) and its stdout and stderr
/// collected (options.in/out are pipes; err is a pipe unless it is same_as_stdout()), all
/// three served together so no pipe fills and blocks either side. A child that closes its
/// stdin early loses the rest of the input, nothing else.
/// @throw ProcessError when it cannot start, or when it has not ended within `timeout`
/// (it is killed then).
ProcessOutput run_to_end(SpawnOptions options, std::string_view input,
                         std::chrono::nanoseconds timeout);

/// The parent's environment with each NAME=value of `set` replacing (or adding) its NAME.
std::vector<std::string> environment_with(const std::vector<std::string>& set);

}  // namespace rac::rt
