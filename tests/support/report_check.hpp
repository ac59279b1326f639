#pragma once
// The schema check every report a test writes goes through: TempDir runs it on its folder
// before removing it, so any report.json a test leaves there (rac campaign --out, a console
// campaign, a report written in-process) is validated against docs/report.schema.json, with
// the traces beside it, by tests/report/check_reports.py (python3-jsonschema, as scripts/setup
// installs it). A failing check is a test failure in the test that wrote the report.
#include <filesystem>
#include <string>
#include <vector>

namespace rac::test {

struct ReportCheck {
  std::vector<std::filesystem::path> reports;  // the report.json files found and checked
  bool ok = true;                              // every one (and its traces) checked
  std::string output;                          // the checker's lines (or why it did not run)
};

/// Checks every report.json under `dir` (recursively). No report found: ok, nothing run.
[[nodiscard]] ReportCheck check_reports_under(const std::filesystem::path& dir);

}  // namespace rac::test
