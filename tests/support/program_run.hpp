#pragma once
// Runs one of our programs (from the build's bin directory) to its end, through the product's
// child-process helper (rt/core/process): no shell, stdin empty, stdout and stderr read together
// so neither pipe can fill and block. A test target using it links rac_rt_core.
#include <chrono>
#include <sstream>
#include <string>
#include <vector>

#include "rt/core/process/child_process.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::test {

struct ProgramRun {
  int exit_code = -1;  ///< -1 when a signal ended it
  std::string out;     ///< stdout, with stderr too when asked for it merged
  std::string err;     ///< stderr, when it was kept apart
};

enum class Stderr { kApart, kMergedIntoOut };

/// Runs `tool` with `args` split at spaces (the tests' paths have none) and `extra` appended
/// as whole arguments. @throw rt::ProcessError when it cannot start or outlives `timeout`.
inline ProgramRun run_program(const std::string& tool, const std::string& args,
                              Stderr stderr_to = Stderr::kApart,
                              const std::vector<std::string>& extra = {},
                              std::chrono::seconds timeout = std::chrono::seconds(600)) {
  rt::SpawnOptions o{.argv = {(bin_dir() / tool).string()}};
  std::istringstream words(args);
  for (std::string w; words >> w;) o.argv.push_back(w);
  o.argv.insert(o.argv.end(), extra.begin(), extra.end());
  o.in = rt::Stdio::pipe();
  o.out = rt::Stdio::pipe();
  o.err = stderr_to == Stderr::kMergedIntoOut ? rt::Stdio::same_as_stdout() : rt::Stdio::pipe();
  const rt::ProcessOutput r = rt::run_to_end(o, "", timeout);
  return ProgramRun{r.status.code, r.out, r.err};
}

}  // namespace rac::test
