#pragma once
// The simulated cell as a child process: `rac campaign` (and `rac run --sim`) start cellsim
// from the directory of their own executable, read the names of its links from its standard
// output, and stop it when they are done.
//
// Contract with cellsim (io/sim/cellsim_main.cpp, `cellsim run`): after it has created its
// shared memory and ptys it prints one `key=value` line per link and then `ready`:
//   clock=<shm name>        (only with --clock sim: the lock-step clock it masters)
//   jr3=<shm name>          the JR3 data area it writes
//   alter=<pty path>        the host side of the ALTER line
//   supervisor=<pty path>   the host side of the supervisor line
// Anything else it prints before `ready` is passed through to our stderr. It ends on SIGTERM
// or when its standard input closes (so it never outlives a crashed rac).
#include <sys/types.h>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rt/core/process/child_process.hpp"

namespace rac::cell {

class CellsimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CellsimProcess {
 public:
  /// Starts `<bin_dir>/cellsim run <args...>` and waits (real time, up to `timeout_s`) for
  /// `ready`. @throw CellsimError with cellsim's last output when it fails or times out.
  /// After `ready`, cellsim's further output goes to `log_file` (discarded when empty), so
  /// its pipe never fills and blocks it.
  CellsimProcess(const std::filesystem::path& bin_dir, const std::vector<std::string>& args,
                 const std::filesystem::path& log_file = {}, double timeout_s = 20);
  CellsimProcess(const CellsimProcess&) = delete;
  CellsimProcess& operator=(const CellsimProcess&) = delete;
  ~CellsimProcess();

  /// A link announced before `ready`. @throw CellsimError when cellsim did not announce it.
  [[nodiscard]] const std::string& link(const std::string& key) const;
  [[nodiscard]] bool has(const std::string& key) const { return links_.count(key) != 0; }
  [[nodiscard]] pid_t pid() const noexcept { return child_.pid(); }
  /// Sends SIGTERM and reaps the process (SIGKILL after 3 s). Idempotent.
  void stop() noexcept;

 private:
  // stdin and stdout are pipes: closing stdin tells cellsim we are gone.
  rt::ChildProcess child_;
  std::thread output_;  // copies cellsim's output to the log after `ready`
  std::map<std::string, std::string> links_;
};

/// The directory of the running executable (/proc/self/exe), where rac finds cellsim.
std::filesystem::path own_bin_dir();

}  // namespace rac::cell
