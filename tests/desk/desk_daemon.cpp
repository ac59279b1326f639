#include "tests/desk/desk_daemon.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace rac::test::desk {
namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

DeskDaemon::DeskDaemon(const TempDir& dir, const std::vector<std::string>& extra,
                       std::filesystem::path config_dir)
    : socket_(dir / "console.sock"), log_(dir / "daemon.log") {
  if (config_dir.empty()) config_dir = source_dir() / "config";
  std::vector<std::string> args{(bin_dir() / "rac").string(),
                                "run",
                                "--clock",
                                "sim",
                                "--socket",
                                socket_.string(),
                                "--config-dir",
                                config_dir.string(),
                                "--out",
                                (dir / "out").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
  posix_spawn_file_actions_destroy(&actions);
}

DeskDaemon::~DeskDaemon() {
  if (pid_ <= 0 || exited()) return;
  ::kill(pid_, SIGTERM);
  if (!wait_exit(std::chrono::seconds(10))) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
}

bool DeskDaemon::exited() {
  if (reaped_) return true;
  reaped_ = ::waitpid(pid_, &status_, WNOHANG) == pid_;
  return reaped_;
}

std::optional<std::uint16_t> DeskDaemon::wait_ready(std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  static const std::regex desk_line(R"(rac: desk on http://[0-9.]+:([0-9]+)/)");
  while (pid_ > 0 && !exited() && std::chrono::steady_clock::now() < until) {
    const std::string text = read_text(log_);
    if (text.find("rac: console on") != std::string::npos) {
      std::smatch m;
      if (std::regex_search(text, m, desk_line)) return static_cast<std::uint16_t>(std::stoi(m[1]));
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return std::nullopt;
}

std::optional<int> DeskDaemon::wait_exit(std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (pid_ > 0 && std::chrono::steady_clock::now() < until) {
    if (exited()) return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::nullopt;
}

std::string DeskDaemon::log() const { return read_text(log_); }

std::filesystem::path config_copy(const TempDir& dir,
                                  const std::vector<std::pair<std::string, std::string>>& replace) {
  const auto to = dir / "config";
  std::filesystem::copy(source_dir() / "config", to, std::filesystem::copy_options::recursive);
  std::string toml = read_text(to / "rac.toml");
  for (const auto& [from, with] : replace) {
    const auto at = toml.find(from);
    if (at == std::string::npos) throw std::runtime_error("rac.toml has no '" + from + "'");
    toml.replace(at, from.size(), with);
  }
  std::ofstream(to / "rac.toml") << toml;
  return to;
}

}  // namespace rac::test::desk
