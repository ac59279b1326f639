// The simulated clock is load-independent (issue #14 item 8): a host thread held in real time
// (here every knowledge-base save's fsync, held 6 s each by strace, longer than the 5 s after
// which cellsim used to go on without a participant and the 2 s supervisor timeout) changes
// nothing in the campaign's report: the same insertions, motions, forces, simulated times, KB
// growth, ALTER counts and event log as an unstalled run.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "tests/cell/faults/fault_campaign_run.hpp"

namespace {
using rac::test::faults::CampaignRun;
using rac::test::faults::json;
using rac::test::faults::kSourceConfig;
using rac::test::faults::read_file;

// Exit status and output of a shell command.
int shell(const std::string& cmd, std::string& output) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return -1;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p) != nullptr) output += buf;
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Why strace cannot hold an fsync here ("" when it can): not installed, or ptrace refused.
std::string strace_unusable() {
  std::string out;
  if (shell("command -v strace", out) != 0)
    return "strace is not installed (scripts/setup installs it)";
  out.clear();
  if (shell("strace -f -o /dev/null -e trace=fsync -e inject=fsync:delay_enter=1 true", out) != 0)
    return "strace cannot trace here (ptrace refused?): " + out;
  return "";
}

// Two insertions at the large offset: the first learns a pattern, so its EKB save (an fsync
// of the file, then of the directory) happens on the insertion thread mid-session.
void write_learning_campaign(const std::filesystem::path& file) {
  std::ofstream(file) << "parts = \"circular-chamfered\"\n"
                         "kb = \"kb/pkb_taught_chamfered.csv\"\n"
                         "seed = 1\n"
                         "[[insertion]]\n"
                         "offset = [-2.5, -2.5, 0.0]\n"
                         "learning = \"ON\"\n"
                         "repeat = 2\n";
}

void run(CampaignRun& r, const std::string& prefix, const std::filesystem::path& campaign) {
  const std::string cmd = prefix + (rac::test::bin_dir() / "rac").string() + " campaign " +
                          campaign.string() + " --profile rac --out " + r.dir.path().string() +
                          " --config-dir " + kSourceConfig.string();
  r.exit_code = shell(cmd, r.output);
  if (std::filesystem::exists(r.dir / "report.json"))
    r.report = json::parse(read_file(r.dir / "report.json"));
}

// The report's outcome: everything but the wall-clock figures (NNC processing times, the
// sampler's wake-up latencies, the start time).
json outcome(const json& report) {
  json o;
  for (const auto& ins : report.at("insertions")) {
    json i = ins;
    i.erase("processing_time_s");
    o["insertions"].push_back(i);
  }
  json alter = report.at("alter");
  alter.erase("turnaround_us");
  o["alter"] = alter;
  // The fault records (schema 2) hold faults only: VAL's closing NOALTER, which the drain thread
  // logs whenever it gets to it (before or after the report takes the log), stays in the log.
  o["faults"] = report.at("faults");
  o["summary"] = report.at("summary");
  return o;
}

TEST(SimClockStalls, FsyncsHeldSixSecondsInTheKnowledgeBaseSavesChangeNothingInTheReport) {
  if (const std::string why = strace_unusable(); !why.empty()) GTEST_SKIP() << why;
  CampaignRun plain, held;
  const auto campaign = plain.dir / "learn.toml";
  write_learning_campaign(campaign);
  run(plain, "", campaign);
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  ASSERT_GE(plain.insertion(0).at("new_patterns").get<int>(), 1)
      << "insertion 1 learnt nothing, so no save was held: the test would test nothing";

  // The first save's two fsyncs (the file, its directory), 6 s each. LeakSanitizer cannot run
  // under ptrace (it aborts rac at exit in the ASan build), so the traced run checks no leaks;
  // the plain run above still does.
  const auto trace = held.dir / "fsync.trace";
  run(held,
      "ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" strace -f --seccomp-bpf -y "
      "-o " +
          trace.string() + " -e trace=fsync -e inject=fsync:delay_enter=6000000:when=1..2 ",
      campaign);
  ASSERT_EQ(held.exit_code, 0) << held.output;
  const std::string fsyncs = read_file(trace);
  EXPECT_NE(fsyncs.find(".ekb.kb.tmp"), std::string::npos) << "no EKB save held:\n" << fsyncs;
  // strace counts `when=` per thread: the saving thread (the NNC worker) has its first two
  // fsyncs held, the file's and its directory's; the main thread's report writes at the end
  // may be held too, which the report below must not show either.
  std::string saver;
  std::map<std::string, int> delayed;  // thread id -> held fsyncs
  std::istringstream lines(fsyncs);
  for (std::string line; std::getline(lines, line);) {
    const std::string tid = line.substr(0, line.find(' '));
    if (line.find(".ekb.kb.tmp") != std::string::npos && saver.empty()) saver = tid;
    if (line.find("(DELAYED)") != std::string::npos) ++delayed[tid];
  }
  EXPECT_EQ(delayed[saver], 2) << fsyncs;

  const json a = outcome(plain.report);
  const json b = outcome(held.report);
  for (std::size_t i = 0; i < a.at("insertions").size(); ++i) {
    EXPECT_EQ(b["insertions"][i].dump(1), a["insertions"][i].dump(1)) << "insertion " << i + 1;
  }
  EXPECT_EQ(b["alter"].dump(), a["alter"].dump());
  EXPECT_EQ(b["faults"].dump(1), a["faults"].dump(1));
  EXPECT_EQ(b["summary"].dump(), a["summary"].dump());
}

}  // namespace
