#include "rt/cell/campaign/cellsim_process.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <iostream>

#include "rt/core/process/line_reader.hpp"

namespace rac::cell {
namespace {

rt::ChildProcess start_cellsim(const std::filesystem::path& bin_dir,
                               const std::vector<std::string>& args) {
  const std::filesystem::path exe = bin_dir / "cellsim";
  if (!std::filesystem::exists(exe)) throw CellsimError("cellsim not found at " + exe.string());
  rt::SpawnOptions o{
      .argv = {exe.string(), "run"}, .in = rt::Stdio::pipe(), .out = rt::Stdio::pipe()};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  try {
    return rt::ChildProcess(o);
  } catch (const rt::ProcessError& e) {
    throw CellsimError(e.what());
  }
}

// Copies `fd` to `log` (discarded when it is empty) until the writer closes its end.
void copy_to_end(int fd, const rt::UniqueFd& log) {
  char chunk[4096];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    if (log) (void)!::write(log.get(), chunk, static_cast<std::size_t>(n));
  }
}

}  // namespace

std::filesystem::path own_bin_dir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path();
}

CellsimProcess::CellsimProcess(const std::filesystem::path& bin_dir,
                               const std::vector<std::string>& args,
                               const std::filesystem::path& log_file, double timeout_s)
    : child_(start_cellsim(bin_dir, args)) {
  rt::LineReader out(child_.stdout_pipe().get());
  std::string last_lines;
  const auto give_up =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             std::chrono::duration<double>(timeout_s));
  bool ready = false;
  while (!ready && !out.ended() && std::chrono::steady_clock::now() < give_up) {
    const auto line = out.next(give_up - std::chrono::steady_clock::now());
    if (!line) continue;
    const auto eq = line->find('=');
    if (*line == "ready") {
      ready = true;
    } else if (eq != std::string::npos && line->find(' ') == std::string::npos) {
      links_[line->substr(0, eq)] = line->substr(eq + 1);
    } else {
      std::cerr << "cellsim: " << *line << "\n";
      last_lines = *line;
    }
  }
  if (!ready) {
    stop();
    throw CellsimError("cellsim did not become ready" +
                       (last_lines.empty() ? "" : ": " + last_lines));
  }
  rt::UniqueFd log(log_file.empty()
                       ? -1
                       : ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644));
  output_ =
      std::thread([fd = child_.stdout_pipe().get(), log = std::move(log), rest = out.take_rest()] {
        if (log && !rest.empty()) (void)!::write(log.get(), rest.data(), rest.size());
        copy_to_end(fd, log);
      });
}

CellsimProcess::~CellsimProcess() { stop(); }

const std::string& CellsimProcess::link(const std::string& key) const {
  const auto it = links_.find(key);
  if (it == links_.end()) throw CellsimError("cellsim did not announce '" + key + "='");
  return it->second;
}

void CellsimProcess::stop() noexcept {
  child_.stdin_pipe().reset();
  (void)child_.stop(std::chrono::seconds(3));
  if (output_.joinable()) output_.join();  // cellsim is gone: its pipe is at EOF
  // A cellsim that was killed could not unlink its shared-memory areas; their names carry our
  // pid, so nobody else uses them: remove them (a clean exit already did: ENOENT).
  for (const char* key : {"clock", "jr3"}) {
    if (const auto it = links_.find(key); it != links_.end()) ::shm_unlink(it->second.c_str());
  }
  child_.stdout_pipe().reset();
}

}  // namespace rac::cell
