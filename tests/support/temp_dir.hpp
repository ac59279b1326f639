#pragma once
// Unique temporary directories and names for tests, so `ctest -j` and two checkouts on one
// machine never collide (pid + counter).
#include <filesystem>
#include <string>

namespace rac::test {

/// A fresh directory under $TMPDIR (or /tmp), removed with its contents on destruction.
class TempDir {
 public:
  TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir();
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Directory holding the project's executables (RAC_BIN_DIR from ctest, else next to the test).
std::filesystem::path bin_dir();
/// The source tree (RAC_SOURCE_DIR from ctest).
std::filesystem::path source_dir();

}  // namespace rac::test
