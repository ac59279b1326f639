#include "io/val/sim/valsim_process.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/val/val_error.hpp"

extern char** environ;

namespace rac::val {

ValsimProcess::ValsimProcess(const std::filesystem::path& exe_path,
                             const std::vector<std::string>& args, std::string history_file)
    : history_file_(std::move(history_file)) {
  int in[2], out[2];
  if (::pipe(in) != 0 || ::pipe(out) != 0) throw ValError("valsim: pipe failed");
  const std::string exe = exe_path.string();
  std::vector<std::string> all{exe, "--history", history_file_};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_addclose(&fa, in[1]);
  posix_spawn_file_actions_addclose(&fa, out[0]);
  const int rc = ::posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(in[0]);
  ::close(out[1]);
  to_child_ = in[1];
  from_child_ = out[0];
  if (rc != 0) throw ValError("valsim: cannot start " + exe);
  for (int i = 0; i < 3; ++i) {
    const std::string line = read_line();
    if (line.rfind("ALTER_LINE ", 0) == 0)
      alter_line_ = line.substr(11);
    else if (line.rfind("SUPERVISOR_LINE ", 0) == 0)
      supervisor_line_ = line.substr(16);
    else
      link_line_ = line;
  }
  if (alter_line_.empty() || supervisor_line_.empty())
    throw ValError("valsim: no line names printed");
}

ValsimProcess::~ValsimProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
  }
  if (to_child_ >= 0) ::close(to_child_);
  if (from_child_ >= 0) ::close(from_child_);
}

std::string ValsimProcess::read_line() {
  for (int polls = 0; polls < 100; ++polls) {  // at most 100 x 50 ms without output
    if (const auto nl = buffered_.find('\n'); nl != std::string::npos) {
      std::string line = buffered_.substr(0, nl);
      buffered_.erase(0, nl + 1);
      return line;
    }
    pollfd p{from_child_, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    char buf[512];
    const ssize_t n = ::read(from_child_, buf, sizeof buf);
    if (n <= 0) throw ValError("valsim: its output ended");
    buffered_.append(buf, static_cast<std::size_t>(n));
  }
  throw ValError("valsim: no output line in time");
}

std::vector<std::string> ValsimProcess::control(const std::string& command) {
  const std::string line = command + "\n";
  if (::write(to_child_, line.data(), line.size()) != static_cast<ssize_t>(line.size())) {
    throw ValError("valsim: cannot write a control command");
  }
  std::vector<std::string> reply;
  for (std::string l = read_line(); l != "."; l = read_line()) reply.push_back(l);
  return reply;
}

long long ValsimProcess::status_value(const std::string& key) {
  for (const auto& line : control("STATUS")) {
    const auto at = line.find(" " + key + "=");
    if (line.rfind("STATUS ", 0) != 0 || at == std::string::npos) continue;
    return std::stoll(line.substr(at + key.size() + 2));
  }
  return -1;
}

int ValsimProcess::quit() {
  (void)control("QUIT");
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  std::ifstream in(history_file_);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    AppliedReply r;
    unsigned long long session = 0, cycle = 0;
    unsigned seq = 0, flags = 0;
    if (std::sscanf(line.c_str(), "%llu,%llu,%u,%u,%lf,%lf,%lf,%lf,%lf,%lf", &session, &cycle, &seq,
                    &flags, &r.values.dx, &r.values.dy, &r.values.dz, &r.values.drx, &r.values.dry,
                    &r.values.drz) != 10) {
      throw ValError("valsim history: bad line '" + line + "'");
    }
    r.session = session;
    r.cycle = cycle;
    r.seq = static_cast<std::uint8_t>(seq);
    r.flags = static_cast<std::uint8_t>(flags);
    history_.push_back(r);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace rac::val
