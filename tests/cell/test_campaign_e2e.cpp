// The pipeline end to end: `rac campaign` starts cellsim, and the sampler, the NNC worker and
// the ALTER scheduler run an insertion over real ptys and shared memory on the lock-step clock.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "tests/support/temp_dir.hpp"

namespace {

struct RacRun {
  int exit_code = -1;
  std::string output;
};

RacRun run_rac(const std::string& args) {
  const std::string cmd = (rac::test::bin_dir() / "rac").string() + " " + args + " --config-dir " +
                          (rac::test::source_dir() / "config").string() + " 2>&1";
  RacRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) r.output += buf;
  const int status = p != nullptr ? ::pclose(p) : -1;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

nlohmann::json report(const rac::test::TempDir& d) {
  std::ifstream in(d / "report.json");
  return nlohmann::json::parse(in);
}

const std::set<std::string> kResults{"ok",          "force_limit",  "oscillation", "timeout",
                                     "alter_abort", "sensor_fault", "stopped"};

}  // namespace

TEST(CampaignEndToEnd, OneInsertionRunsThroughTheThreeLoopsAndReports) {
  rac::test::TempDir d;
  const RacRun r = run_rac("campaign circular-chamfered --insertions 1 --profile rac --out " +
                           d.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = report(d);
  EXPECT_EQ(j["clock"], "sim");
  EXPECT_EQ(j["profile"], "rac");
  ASSERT_EQ(j["insertions"].size(), 1u);
  const auto& ins = j["insertions"][0];
  EXPECT_TRUE(kResults.count(ins["result"].get<std::string>())) << ins["result"];
  EXPECT_TRUE(ins["total_motions"].is_number_integer());
  EXPECT_GT(ins["total_motions"].get<int>(), 10);  // it descended at least to the part
  // The settle distribution (issue #12): one read per motion and the bias read, all ended
  // early by the adaptive settle (rac.toml), none later than the fixed settle bound.
  ASSERT_TRUE(ins.contains("settle")) << ins.dump();
  const auto& settle = ins["settle"];
  EXPECT_EQ(settle["reads"].get<int>(), ins["total_motions"].get<int>() + 1) << settle.dump();
  EXPECT_EQ(settle["adaptive"].get<int>(), settle["reads"].get<int>()) << settle.dump();
  EXPECT_GE(settle["min_ms"].get<double>(), 100.0) << "a read before a whole 100 ms span";
  EXPECT_LE(settle["max_ms"].get<double>(), 532.0) << "beyond settle + window";
  EXPECT_GT(j["alter"]["cycles"].get<int>(), 100);
  EXPECT_EQ(j["alter"]["aborts"].get<int>(), 0);
  EXPECT_GT(j["sampler"]["samples"].get<int>(), 1000);
  EXPECT_TRUE(std::filesystem::exists(d / "traces" / "insertion-001.csv"));
  EXPECT_NE(r.output.find("campaign circular-chamfered"), std::string::npos);
}

TEST(CampaignEndToEnd, ABadFaultSpecIsRejectedBeforeAnythingStarts) {
  rac::test::TempDir d;
  const RacRun r =
      run_rac("campaign circular-chamfered --inject warp@cycle=3 --out " + d.path().string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown fault kind 'warp'"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(d / "report.json"));
}

TEST(CampaignEndToEnd, AMissingCampaignIsAClearError) {
  const RacRun r = run_rac("campaign no-such-campaign");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no-such-campaign"), std::string::npos) << r.output;
}

// Faults injected into the pipeline: tests/cell/test_campaign_faults.cpp.
