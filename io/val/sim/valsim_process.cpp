#include "io/val/sim/valsim_process.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/val/val_error.hpp"

namespace rac::val {

namespace {

rt::ChildProcess start_valsim(const std::filesystem::path& exe,
                              const std::vector<std::string>& args,
                              const std::string& history_file) {
  rt::SpawnOptions o{.argv = {exe.string(), "--history", history_file},
                     .in = rt::Stdio::pipe(),
                     .out = rt::Stdio::pipe()};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  try {
    return rt::ChildProcess(o);
  } catch (const rt::ProcessError& e) {
    throw ValError(std::string("valsim: ") + e.what());
  }
}

}  // namespace

ValsimProcess::ValsimProcess(const std::filesystem::path& exe_path,
                             const std::vector<std::string>& args, std::string history_file)
    : history_file_(std::move(history_file)),
      child_(start_valsim(exe_path, args, history_file_)),
      output_(child_.stdout_pipe().get()) {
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

ValsimProcess::~ValsimProcess() = default;  // the child is stopped (SIGTERM) and reaped

std::string ValsimProcess::read_line() {
  if (auto line = output_.next(kLineTimeout)) return *line;
  throw ValError(output_.ended() ? "valsim: its output ended" : "valsim: no output line in time");
}

std::vector<std::string> ValsimProcess::control(const std::string& command) {
  const std::string line = command + "\n";
  if (::write(child_.stdin_pipe().get(), line.data(), line.size()) !=
      static_cast<ssize_t>(line.size())) {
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
  const rt::ExitStatus status = child_.wait();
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
  return status.code;
}

}  // namespace rac::val
