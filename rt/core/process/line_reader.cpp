#include "rt/core/process/line_reader.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "rt/core/process/child_process.hpp"

namespace rac::rt {

std::optional<std::string> LineReader::buffered_line() {
  const auto nl = buffer_.find('\n');
  if (nl == std::string::npos) return std::nullopt;
  std::string line = buffer_.substr(0, nl);
  buffer_.erase(0, nl + 1);
  return line;
}

std::optional<std::string> LineReader::next(std::chrono::nanoseconds timeout) {
  using SteadyClock = std::chrono::steady_clock;
  const auto until = SteadyClock::now() + timeout;
  for (;;) {
    if (auto line = buffered_line()) return line;
    if (ended_) return std::nullopt;
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(until - SteadyClock::now()).count();
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::max<long long>(left, 0)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) throw ProcessError(std::string("poll: ") + std::strerror(errno), errno);
    if (ready == 0) return std::nullopt;
    char chunk[4096];
    const ssize_t n = ::read(fd_, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ProcessError(std::string("read: ") + std::strerror(errno), errno);
    if (n == 0) ended_ = true;
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

std::string LineReader::take_rest() { return std::exchange(buffer_, {}); }

}  // namespace rac::rt
