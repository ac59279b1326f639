#include "tests/support/temp_dir.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <system_error>

namespace rac::test {

TempDir::TempDir() {
  static std::atomic<unsigned> counter{0};
  const char* base = std::getenv("TMPDIR");
  path_ = std::filesystem::path(base != nullptr ? base : "/tmp") /
          ("rac-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::filesystem::path bin_dir() {
  if (const char* d = std::getenv("RAC_BIN_DIR")) return d;
  return RAC_DEFAULT_BIN_DIR;
}

std::filesystem::path source_dir() {
  if (const char* d = std::getenv("RAC_SOURCE_DIR")) return d;
  return RAC_DEFAULT_SOURCE_DIR;
}

}  // namespace rac::test
