#pragma once
// Test support for the end-to-end fault tests of issue 14 (tests/cell/test_faults_*.cpp): one
// `rac campaign` run in its own directory, its report, fault records and event log, and a
// config copy with edits. tests/cell/test_campaign_faults.cpp builds its richer checks on the same
// run.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/temp_dir.hpp"

namespace rac::test::faults {

using nlohmann::json;

inline const std::filesystem::path kSourceConfig = rac::test::source_dir() / "config";

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

struct CampaignRun {
  rac::test::TempDir dir;
  int exit_code = -1;
  std::string output;
  json report;
  std::string pkb_before;  // the PKB file's bytes before the run (when the caller recorded them)

  [[nodiscard]] const json& insertion(std::size_t i) const { return report.at("insertions").at(i); }
  [[nodiscard]] std::string result(std::size_t i) const {
    return insertion(i).at("result").get<std::string>();
  }
  /// The event log: rac's log lines (spdlog, on stderr) without their stamp, oldest first.
  /// Every fault's detail is one of them, beside the other events (link counters, ALTER
  /// started, planned faults).
  [[nodiscard]] std::vector<std::string> events() const {
    static const std::string kTag = "] [rac] [";
    std::vector<std::string> out;
    std::istringstream lines(output);
    for (std::string line; std::getline(lines, line);) {
      const auto at = line.find(kTag);
      if (at == std::string::npos) continue;
      const auto level_end = line.find("] ", at + kTag.size());
      if (level_end != std::string::npos) out.push_back(line.substr(level_end + 2));
    }
    return out;
  }
  /// The report's fault records (report.json "faults").
  [[nodiscard]] std::vector<json> faults() const {
    std::vector<json> out;
    if (report.contains("faults")) {
      for (const auto& f : report.at("faults")) out.push_back(f);
    }
    return out;
  }
  /// The fault records of `kind` (safety_trip, link_event, ...) and, unless "", `cause`.
  [[nodiscard]] std::vector<json> faults(const std::string& kind,
                                         const std::string& cause = "") const {
    std::vector<json> out;
    for (const auto& f : faults()) {
      if (f.at("kind") == kind && (cause.empty() || f.at("cause") == cause)) out.push_back(f);
    }
    return out;
  }
  [[nodiscard]] int count_faults(const std::string& kind, const std::string& cause = "") const {
    return static_cast<int>(faults(kind, cause).size());
  }
  // The first event line containing `what`, or "".
  [[nodiscard]] std::string event(const std::string& what) const {
    for (const auto& e : events()) {
      if (e.find(what) != std::string::npos) return e;
    }
    return "";
  }
  [[nodiscard]] int count_events(const std::string& what) const {
    int n = 0;
    for (const auto& e : events()) n += e.find(what) != std::string::npos ? 1 : 0;
    return n;
  }
  [[nodiscard]] std::string all_events() const {
    std::string out;
    for (const auto& e : events()) out += "  " + e + "\n";
    for (const auto& f : faults()) out += "  record " + f.dump() + "\n";
    return out;
  }
};

/// `rac campaign <campaign> --profile rac <args>` with its output in run.dir.
// The simulated VAL's own counters: the STATUS line cellsim prints when it stops.
inline std::map<std::string, long long> simulator_status(const CampaignRun& run) {
  std::map<std::string, long long> kv;
  std::istringstream log(read_file(run.dir / "cellsim.log"));
  for (std::string line; std::getline(log, line);) {
    if (line.rfind("STATUS ", 0) != 0) continue;
    std::istringstream words(line);
    for (std::string w; words >> w;) {
      const auto eq = w.find('=');
      if (eq != std::string::npos) kv[w.substr(0, eq)] = std::atoll(w.c_str() + eq + 1);
    }
  }
  return kv;
}

inline void run_campaign(CampaignRun& run, const std::string& campaign, const std::string& args,
                         const std::filesystem::path& config_dir = kSourceConfig) {
  const std::string cmd = (rac::test::bin_dir() / "rac").string() + " campaign " + campaign +
                          " --profile rac " + args + " --out " + run.dir.path().string() +
                          " --config-dir " + config_dir.string() + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) run.output += buf;
  const int status = p != nullptr ? ::pclose(p) : -1;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (std::filesystem::exists(run.dir / "report.json")) {
    run.report = json::parse(read_file(run.dir / "report.json"));
  }
}

/// A copy of the source configuration in `d` with each `from` in rac.toml replaced by `to`
/// (an empty `from` appends `to`).
inline std::filesystem::path config_with(
    const rac::test::TempDir& d, const std::vector<std::pair<std::string, std::string>>& edits) {
  const auto dir = d / "config";
  std::filesystem::copy(kSourceConfig, dir, std::filesystem::copy_options::recursive);
  std::string toml = read_file(dir / "rac.toml");
  for (const auto& [from, to] : edits) {
    if (from.empty()) {
      toml += "\n" + to + "\n";
      continue;
    }
    const auto at = toml.find(from);
    if (at == std::string::npos) {
      ADD_FAILURE() << "rac.toml has no '" << from << "'";
    } else {
      toml.replace(at, from.size(), to);
    }
  }
  std::ofstream(dir / "rac.toml", std::ios::trunc) << toml;
  return dir;
}

// Why a real-clock run tells nothing about the host, or "" when it does: the simulated VAL
// started cycles late (its CPU was taken), or it saw more late replies than the host itself
// measured past its budget (the machine held a reply in the pty's transport, see
// io/val/serial_line.hpp: the host answered in time).
inline std::string machine_decided(const CampaignRun& run) {
  auto val = simulator_status(run);
  const long long starts = val["late_starts"];
  const long long val_late = val["late"];
  const long long host_late = run.report.at("alter").at("late").get<long long>();
  if (starts == 0 && val_late <= host_late) return "";
  return "VAL started " + std::to_string(starts) + " cycles late and saw " +
         std::to_string(val_late) + " late replies where the host measured " +
         std::to_string(host_late) + " past its budget (transport delay up to " +
         std::to_string(val["late_delay_max_us"]) + " us)";
}

// alter-stall acts in real time. A run the machine decided (above) tells nothing about the
// host: run again, twice at most, then skip saying why.
inline std::unique_ptr<CampaignRun> real_clock_run(const std::string& injects, std::string& why) {
  static rac::test::TempDir cfg;
  static const auto config = config_with(
      cfg, {{"max_steps = 400", "max_steps = 6"}, {"stale_cycles = 40 ", "stale_cycles = 800 "}});
  for (int i = 0; i < 3; ++i) {
    auto run = std::make_unique<CampaignRun>();
    run_campaign(*run, "circular-chamfered", "--clock real --insertions 1 " + injects, config);
    if (!run->report.contains("alter")) return run;  // the test's assertions say what failed
    why = machine_decided(*run);
    if (why.empty()) return run;
  }
  return nullptr;
}

#define RAC_REAL_CLOCK_RUN(run, injects)         \
  std::string why;                               \
  const auto run = real_clock_run(injects, why); \
  if (!run) GTEST_SKIP() << "the machine decided all 3 runs; the last: " << why

}  // namespace rac::test::faults
