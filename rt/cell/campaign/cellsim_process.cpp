#include "rt/cell/campaign/cellsim_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <thread>

namespace rac::cell {
namespace {

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

}  // namespace

std::filesystem::path own_bin_dir() { return std::filesystem::read_symlink("/proc/self/exe").parent_path(); }

CellsimProcess::CellsimProcess(const std::filesystem::path& bin_dir,
                               const std::vector<std::string>& args,
                               const std::filesystem::path& log_file, double timeout_s) {
  const std::filesystem::path exe = bin_dir / "cellsim";
  if (!std::filesystem::exists(exe)) throw CellsimError("cellsim not found at " + exe.string());
  int out_pipe[2];
  int in_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(in_pipe, O_CLOEXEC) != 0) {
    throw CellsimError(std::string("pipe: ") + std::strerror(errno));
  }
  std::vector<std::string> argv_s{exe.string(), "run"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) throw CellsimError(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    ::dup2(in_pipe[0], STDIN_FILENO);
    ::dup2(out_pipe[1], STDOUT_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(in_pipe[0]);
  out_fd_ = out_pipe[0];
  in_fd_ = in_pipe[1];

  std::string buffer;
  std::string last_lines;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool ready = false;
  while (!ready) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(give_up - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{out_fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    char chunk[4096];
    const ssize_t n = ::read(out_fd_, chunk, sizeof chunk);
    if (n <= 0) break;  // cellsim exited
    buffer.append(chunk, static_cast<std::size_t>(n));
    for (auto nl = buffer.find('\n'); nl != std::string::npos; nl = buffer.find('\n')) {
      const std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      if (line == "ready") {
        ready = true;
        break;
      }
      const auto eq = line.find('=');
      if (eq != std::string::npos && line.find(' ') == std::string::npos) {
        links_[line.substr(0, eq)] = line.substr(eq + 1);
      } else {
        std::cerr << "cellsim: " << line << "\n";
        last_lines = line;
      }
    }
  }
  if (!ready) {
    stop();
    throw CellsimError("cellsim did not become ready" + (last_lines.empty() ? "" : ": " + last_lines));
  }
  const int log_fd = log_file.empty() ? -1
                                      : ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  output_ = std::thread([fd = out_fd_, log_fd, rest = std::move(buffer)] {
    if (log_fd >= 0 && !rest.empty()) (void)!::write(log_fd, rest.data(), rest.size());
    char chunk[4096];
    for (;;) {
      const ssize_t n = ::read(fd, chunk, sizeof chunk);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      if (log_fd >= 0) (void)!::write(log_fd, chunk, static_cast<std::size_t>(n));
    }
    if (log_fd >= 0) ::close(log_fd);
  });
}

CellsimProcess::~CellsimProcess() { stop(); }

const std::string& CellsimProcess::link(const std::string& key) const {
  const auto it = links_.find(key);
  if (it == links_.end()) throw CellsimError("cellsim did not announce '" + key + "='");
  return it->second;
}

void CellsimProcess::stop() noexcept {
  close_fd(in_fd_);
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 300; ++i) {
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      pid_ = -1;
    }
  }
  if (output_.joinable()) output_.join();  // cellsim is gone: its pipe is at EOF
  close_fd(out_fd_);
}

}  // namespace rac::cell
