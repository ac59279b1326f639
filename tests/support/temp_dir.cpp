#include "tests/support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include "tests/support/report_check.hpp"

namespace rac::test {

TempDir::TempDir() {
  static std::atomic<unsigned> counter{0};
  const char* base = std::getenv("TMPDIR");
  path_ = std::filesystem::path(base != nullptr ? base : "/tmp") /
          ("rac-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::create_directories(path_);
}

namespace {

// Every report a test wrote here is checked before it goes (report_check.hpp).
void check_reports_before_removal(const std::filesystem::path& dir) {
  const ReportCheck check = check_reports_under(dir);
  if (check.reports.empty()) return;
  if (check.ok) {
    std::printf("report check: %zu report(s) under %s valid against docs/report.schema.json\n",
                check.reports.size(), dir.c_str());
    return;
  }
  const auto* unit = ::testing::UnitTest::GetInstance();
  if (unit->current_test_info() != nullptr || unit->current_test_suite() != nullptr) {
    ADD_FAILURE() << "a report this test wrote does not check against docs/report.schema.json:\n"
                  << check.output;
    return;
  }
  // Outside any test (a static folder removed after the run): gtest can no longer fail it.
  std::fprintf(stderr, "FAIL: a report under %s does not check:\n%s", dir.c_str(),
               check.output.c_str());
  std::_Exit(1);
}

}  // namespace

TempDir::~TempDir() {
  check_reports_before_removal(path_);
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
