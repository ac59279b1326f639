#include "rt/core/run_delay.hpp"

#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

namespace rac::rt {

RunDelayProbe::RunDelayProbe() {
  const std::string path =
      "/proc/self/task/" + std::to_string(::syscall(SYS_gettid)) + "/schedstat";
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
}

RunDelayProbe::~RunDelayProbe() {
  if (fd_ >= 0) ::close(fd_);
}

Nanos RunDelayProbe::read() const noexcept {
  if (fd_ < 0) return 0;
  char buf[96];
  const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
  if (n <= 0) return 0;
  buf[n] = '\0';
  char* end = nullptr;
  (void)std::strtoull(buf, &end, 10);                          // time on the CPU
  return static_cast<Nanos>(std::strtoull(end, nullptr, 10));  // time waiting for one
}

}  // namespace rac::rt
