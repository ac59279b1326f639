#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rt/cell/campaign/campaign_report.hpp"
#include "tests/support/temp_dir.hpp"

using namespace rac::cell;

TEST(CampaignReport, JsonHasTheDocumentedShapeWithIntegerCounts) {
  CampaignReport r;
  r.campaign = "circular-chamfered";
  r.clock = "sim";
  r.profile = "original";
  InsertionReport i;
  i.index = 1;
  i.parts = "circular-chamfered";
  i.offset = {-0.8, -0.4, 0};
  i.learning = "ON";
  i.result = "ok";
  r.insertions.push_back(i);
  const auto j = nlohmann::json::parse(to_json(r));
  EXPECT_EQ(j["clock"], "sim");
  const auto& ins = j["insertions"][0];
  for (const char* k : {"index", "new_patterns", "alignment_motions", "total_motions"}) {
    EXPECT_TRUE(ins[k].is_number_integer()) << k;
  }
  EXPECT_TRUE(ins["learnt_motions"].is_array());
  for (const char* k : {"cycles", "late", "repeated", "aborts", "near_misses"}) {
    EXPECT_TRUE(j["alter"][k].is_number_integer()) << k;
  }
  EXPECT_TRUE(j["alter"]["turnaround_us"].contains("p999"));
  EXPECT_TRUE(j["sampler"]["wakeup_latency_us"].contains("max"));
  EXPECT_TRUE(j["rt"].contains("preempt_rt"));
  std::ostringstream table;
  print_table(table, r);
  EXPECT_NE(table.str().find("(-0.80, -0.40, 0.00)"), std::string::npos);
}

TEST(CampaignReport, AtomicWriteReplacesTheWholeFileAndLeavesNoTemporary) {
  rac::test::TempDir d;
  const auto f = d / "report.json";
  write_file_atomically(f, "first\n");
  write_file_atomically(f, "second\n");
  std::ifstream in(f);
  std::string s((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(s, "second\n");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(d.path())) ++files;
  EXPECT_EQ(files, 1);
  EXPECT_THROW(write_file_atomically(d / "missing-dir" / "x", "x"), std::runtime_error);
}
