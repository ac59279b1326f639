#pragma once
// valsim as a child process (fault tests, turnaround benchmark): started with its own pty
// pairs, driven through its stdin control channel, stopped with QUIT (which writes its
// motion history). Not RT: set-up and test code.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "io/val/sim/val_simulator.hpp"
#include "rt/core/process/child_process.hpp"
#include "rt/core/process/line_reader.hpp"

namespace rac::val {

class ValsimProcess {
 public:
  /// Starts the valsim executable `exe` with `args` (plus --history into `history_file`) and
  /// reads the pty names it prints. @throw ValError when it does not start or print them.
  ValsimProcess(const std::filesystem::path& exe, const std::vector<std::string>& args,
                std::string history_file);
  ValsimProcess(const ValsimProcess&) = delete;
  ValsimProcess& operator=(const ValsimProcess&) = delete;
  ~ValsimProcess();

  [[nodiscard]] const std::string& alter_line() const { return alter_line_; }
  [[nodiscard]] const std::string& supervisor_line() const { return supervisor_line_; }
  [[nodiscard]] const std::string& link_description() const { return link_line_; }

  /// Runs a command through valsim's stdin; returns its reply lines.
  std::vector<std::string> control(const std::string& command);
  /// The value of `key` in valsim's STATUS line (key=value), or -1.
  long long status_value(const std::string& key);
  /// QUIT, wait for the exit, and read the history. @return the exit status.
  int quit();
  /// The applied replies valsim recorded (after quit()).
  [[nodiscard]] const std::vector<AppliedReply>& history() const { return history_; }

 private:
  // The longest valsim may stay silent where a line is due (5 s: it used to be 100 polls of
  // 50 ms without output).
  static constexpr std::chrono::seconds kLineTimeout{5};
  std::string read_line();
  std::string history_file_;
  rt::ChildProcess child_;  // stdin: control commands; stdout: their replies
  rt::LineReader output_;
  std::string alter_line_, supervisor_line_, link_line_;
  std::vector<AppliedReply> history_;
};

}  // namespace rac::val
