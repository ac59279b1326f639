// The pipeline end to end: `rac campaign` starts cellsim, and the sampler, the NNC worker and
// the ALTER scheduler run an insertion over real ptys and shared memory on the lock-step clock.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/program_run.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using rac::test::ProgramRun;

ProgramRun run_rac(const std::string& args) {
  return rac::test::run_program("rac", args, rac::test::Stderr::kMergedIntoOut,
                                {"--config-dir", (rac::test::source_dir() / "config").string()});
}

nlohmann::json report(const rac::test::TempDir& d) {
  std::ifstream in(d / "report.json");
  return nlohmann::json::parse(in);
}

// The report without what is measured in real time (the NNC's CPU time, the start date): on
// the lock-step clock everything else is decided by the simulated cell and the code alone.
nlohmann::json without_real_time(nlohmann::json j) {
  j.erase("started_utc");
  j["nnc"] = nullptr;
  for (auto& ins : j["insertions"]) ins.erase("processing_time_s");
  return j;
}

}  // namespace

// What one insertion of the shipped campaign gives on the simulated clock (figures from
// `rac campaign circular-chamfered --insertions 1 --profile rac`, the same on every run and
// every load, see README "The lock-step clock"). A change of any of them is a behaviour change
// of the controller or of the simulated cell: its own commit, which updates them.
TEST(CampaignEndToEnd, OneInsertionRunsThroughTheThreeLoopsAndGivesItsKnownResult) {
  rac::test::TempDir d;
  const ProgramRun r = run_rac("campaign circular-chamfered --insertions 1 --profile rac --out " +
                               d.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = report(d);
  EXPECT_EQ(j["clock"], "sim");
  EXPECT_EQ(j["profile"], "rac");
  ASSERT_EQ(j["insertions"].size(), 1u);
  const auto& ins = j["insertions"][0];
  // The table's row.
  EXPECT_EQ(ins["result"], "ok") << ins.dump();
  EXPECT_EQ(ins["total_motions"], 57) << ins.dump();
  EXPECT_EQ(ins["alignment_motions"], 3) << ins.dump();
  EXPECT_EQ(ins["exploration_motions"], 6) << ins.dump();
  EXPECT_EQ(ins["new_patterns"], 0) << ins.dump();
  EXPECT_EQ(ins["kb_size"], 12) << ins.dump();
  EXPECT_DOUBLE_EQ(ins["depth_mm"].get<double>(), 12.0) << ins.dump();
  EXPECT_DOUBLE_EQ(ins["insertion_time_s"].get<double>(), 11.943) << ins.dump();
  EXPECT_NEAR(ins["max_force_lb"].get<double>(), 7.682493873402734, 1e-6) << ins.dump();
  EXPECT_NEAR(ins["mean_force_lb"].get<double>(), 0.3465622392020985, 1e-6) << ins.dump();
  EXPECT_EQ(ins["comment"], "") << ins.dump();
  // The settle distribution (issue #12): one read per motion and the bias read, all ended
  // early by the adaptive settle (rac.toml), at these simulated times.
  const nlohmann::json settle = {{"reads", 58},     {"adaptive", 58},  {"fixed", 0},
                                 {"timeout", 0},    {"shaved", 0},     {"min_ms", 100.0},
                                 {"p10_ms", 121.0}, {"p50_ms", 149.0}, {"p90_ms", 198.0},
                                 {"max_ms", 373.0}};
  EXPECT_EQ(ins["settle"], settle) << ins["settle"].dump();
  // The loops' counters on the simulated clock: 28 ms ALTER cycles and the 1 kHz simulated
  // sampler over the insertion's 11.943 s, no late reply (lock-step charges no turnaround).
  EXPECT_EQ(j["alter"]["cycles"], 427) << j["alter"].dump();
  EXPECT_EQ(j["alter"]["late"], 0);
  EXPECT_EQ(j["alter"]["repeated"], 0);
  EXPECT_EQ(j["alter"]["aborts"], 0);
  EXPECT_TRUE(j["alter"]["turnaround_us"].is_null());
  EXPECT_EQ(j["sampler"]["samples"], 11943) << j["sampler"].dump();
  EXPECT_EQ(j["sampler"]["overruns"], 0);
  EXPECT_TRUE(j["faults"].empty()) << j["faults"].dump();
  // One trace row per confirmed motion, after its header.
  std::ifstream trace(d / "traces" / "insertion-001.csv");
  int rows = 0;
  for (std::string line; std::getline(trace, line);) ++rows;
  EXPECT_EQ(rows, 1 + 57);
  EXPECT_NE(r.out.find("insertion 1/1: ok, 57 motions (3 alignment), 0 new patterns"),
            std::string::npos)
      << r.out;
}

// Two runs of the same campaign give the same report, bar what is measured in real time: the
// second insertion too (the campaign's reposition and reset between insertions).
TEST(CampaignEndToEnd, TwoRunsOfACampaignGiveTheSameReport) {
  rac::test::TempDir first;
  rac::test::TempDir second;
  for (const auto* d : {&first, &second}) {
    const ProgramRun r = run_rac("campaign circular-chamfered --insertions 2 --profile rac --out " +
                                 d->path().string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
  }
  const auto a = without_real_time(report(first));
  const auto b = without_real_time(report(second));
  ASSERT_EQ(a["insertions"].size(), 2u);
  EXPECT_EQ(a["insertions"][1]["total_motions"], 53) << a["insertions"][1].dump();
  EXPECT_EQ(a["insertions"], b["insertions"]) << nlohmann::json::diff(a, b).dump();
  EXPECT_EQ(a["alter"], b["alter"]);
  EXPECT_EQ(a["sampler"], b["sampler"]);
  EXPECT_EQ(a["faults"], b["faults"]);
  EXPECT_EQ(a["summary"], b["summary"]);
  EXPECT_EQ(a, b) << nlohmann::json::diff(a, b).dump();
}

TEST(CampaignEndToEnd, ABadFaultSpecIsRejectedBeforeAnythingStarts) {
  rac::test::TempDir d;
  const ProgramRun r =
      run_rac("campaign circular-chamfered --inject warp@cycle=3 --out " + d.path().string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("unknown fault kind 'warp'"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(d / "report.json"));
}

TEST(CampaignEndToEnd, AMissingCampaignIsAClearError) {
  const ProgramRun r = run_rac("campaign no-such-campaign");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("no-such-campaign"), std::string::npos) << r.out;
}

// Faults injected into the pipeline: tests/cell/faults/test_campaign_faults.cpp.
