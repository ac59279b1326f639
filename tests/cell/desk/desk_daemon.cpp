#include "tests/cell/desk/desk_daemon.hpp"

#include <fstream>
#include <regex>
#include <stdexcept>
#include <thread>

namespace rac::test::desk {
namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

rt::ChildProcess start_daemon(const TempDir& dir, const std::vector<std::string>& extra,
                              const std::filesystem::path& socket, const std::filesystem::path& log,
                              std::filesystem::path config_dir) {
  if (config_dir.empty()) config_dir = source_dir() / "config";
  rt::SpawnOptions o{
      .argv = {(bin_dir() / "rac").string(), "run", "--clock", "sim", "--socket", socket.string(),
               "--config-dir", config_dir.string(), "--out", (dir / "out").string()},
      .out = rt::Stdio::to_file(log),
      .err = rt::Stdio::same_as_stdout()};
  o.argv.insert(o.argv.end(), extra.begin(), extra.end());
  return rt::ChildProcess(o);
}

}  // namespace

DeskDaemon::DeskDaemon(const TempDir& dir, const std::vector<std::string>& extra,
                       std::filesystem::path config_dir)
    : socket_(dir / "console.sock"),
      log_(dir / "daemon.log"),
      child_(start_daemon(dir, extra, socket_, log_, std::move(config_dir))) {}

DeskDaemon::~DeskDaemon() { (void)child_.stop(std::chrono::seconds(10)); }

std::optional<std::uint16_t> DeskDaemon::wait_ready(std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  static const std::regex desk_line(R"(rac: desk on http://[0-9.]+:([0-9]+)/)");
  while (child_.running() && std::chrono::steady_clock::now() < until) {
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
  const auto status = child_.wait_for(timeout);
  if (!status) return std::nullopt;
  return status->shell_code();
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
