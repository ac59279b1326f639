#pragma once
// Test support for the end-to-end fault tests of issue 14 (tests/cell/faults/test_faults_*.cpp):
// one `rac campaign` run in its own directory, its report, fault records and event log, and a
// config copy with edits. tests/cell/faults/test_campaign_faults.cpp builds its richer checks on
// the same run.
#include <gtest/gtest.h>

#include <algorithm>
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

#include "tests/support/program_run.hpp"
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
  const ProgramRun r =
      run_program("rac", "campaign " + campaign + " --profile rac " + args, Stderr::kMergedIntoOut,
                  {"--out", run.dir.path().string(), "--config-dir", config_dir.string()});
  run.output += r.out;
  run.exit_code = r.exit_code;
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

// Why the machine, not the code, decided a real-clock run; "" when it did not. Judged on the
// run itself, from both ends of the link:
//  - VAL started cycles late: its own thread was kept from its CPU (VAL's late_starts);
//  - VAL saw more late replies than the host measured past its budget: the host answered in
//    time and the transport (the pty's kernel worker, SCHED_OTHER) held the replies;
//  - the host measured a late reply nobody staged while its ALTER thread ran without
//    SCHED_FIFO (report rt.sched_fifo false): a loaded machine's scheduler, not the code.
// An unstaged late reply the host measured with SCHED_FIFO is the code's: not excused. (The
// host's turnaround runs from the request's last byte read to the reply's last byte written,
// so its wake-up is not in it; under SCHED_FIFO only its own work and waits are.)
inline std::string machine_stalled(const CampaignRun& run) {
  auto val = simulator_status(run);
  const long long host_late = run.report.at("alter").at("late").get<long long>();
  int unstaged = 0;
  double worst_ms = 0;
  for (const auto& f : run.faults("link_event", "late_reply")) {
    if (f.at("injected") == true) continue;
    ++unstaged;
    worst_ms = std::max(worst_ms, f.at("value").is_number() ? f.at("value").get<double>() : 0.0);
  }
  std::ostringstream why;
  if (val["late_starts"] > 0) {
    why << "the simulated VAL started " << val["late_starts"] << " cycles late (its thread waited "
        << "for a CPU; its lag up to " << val["sim_lag_max_us"] << " us); ";
  }
  if (val["late"] > host_late) {
    why << "VAL saw " << val["late"] << " late replies where the host measured " << host_late
        << " past its budget: the transport held replies sent in time (up to "
        << val["late_delay_max_us"] << " us beyond the wire); ";
  }
  if (unstaged > 0 && run.report.at("rt").at("sched_fifo") == false) {
    why << "the host's ALTER thread ran without SCHED_FIFO and replied late " << unstaged
        << " times nobody staged (up to " << worst_ms << " ms); ";
  }
  return why.str();
}

// alter-stall acts in real time: one run, judged on itself (above). A run the machine decided
// tells nothing about the host, and the test says so instead of passing or failing.
inline std::unique_ptr<CampaignRun> real_clock_run(const std::string& injects) {
  static rac::test::TempDir cfg;
  static const auto config = config_with(
      cfg, {{"max_steps = 400", "max_steps = 6"}, {"stale_cycles = 40 ", "stale_cycles = 800 "}});
  auto run = std::make_unique<CampaignRun>();
  run_campaign(*run, "circular-chamfered", "--clock real --insertions 1 " + injects, config);
  return run;
}

#define RAC_REAL_CLOCK_RUN(run, injects)                               \
  const auto run = real_clock_run(injects);                            \
  if (run->report.contains("alter")) {                                 \
    if (const std::string why = machine_stalled(*run); !why.empty()) { \
      GTEST_SKIP() << "the machine decided this run: " << why;         \
    }                                                                  \
  }

}  // namespace rac::test::faults
