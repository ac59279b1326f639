#include "tests/support/report_check.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <system_error>

#include "tests/support/temp_dir.hpp"

namespace rac::test {
namespace {

std::string quoted(const std::filesystem::path& p) {
  std::string out(1, '\'');
  for (const char c : p.string()) {
    if (c == '\'') {
      out.append("'\\''");
    } else {
      out.push_back(c);
    }
  }
  out.push_back('\'');
  return out;
}

std::vector<std::filesystem::path> reports_under(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->path().filename() == "report.json" && it->is_regular_file(ec))
      out.push_back(it->path());
  }
  return out;
}

}  // namespace

ReportCheck check_reports_under(const std::filesystem::path& dir) {
  ReportCheck check;
  check.reports = reports_under(dir);
  if (check.reports.empty()) return check;
  std::vector<std::filesystem::path> args{RAC_PYTHON3,
                                          source_dir() / "tests" / "report" / "check_reports.py",
                                          source_dir() / "docs" / "report.schema.json"};
  args.insert(args.end(), check.reports.begin(), check.reports.end());
  std::string cmd;
  for (const auto& a : args) {
    cmd.append(quoted(a));
    cmd.push_back(' ');
  }
  cmd.append("2>&1");
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) {
    check.ok = false;
    check.output = "cannot run " + cmd;
    return check;
  }
  char buf[1024];
  while (std::fgets(buf, sizeof buf, p) != nullptr) check.output += buf;
  const int status = ::pclose(p);
  check.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!check.ok && check.output.empty()) check.output = "check_reports.py failed: " + cmd;
  return check;
}

}  // namespace rac::test
