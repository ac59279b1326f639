// The trace CSV (rt/cell/campaign/trace_csv.hpp) and the report fields a user's tools rely on:
// a reason with commas and quotes stays one field, every row has the header's field count,
// the file reads back into the same steps, and a malformed file is refused with its line.
// The report names its schema, software and host, and gives null for the simulated clock's
// latencies instead of 0.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/campaign/trace_csv.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using namespace rac::cell;

InsertionReport insertion_with_awkward_text() {
  InsertionReport ins;
  ins.index = 7;
  StepTrace s;
  s.step = 1;
  s.time_s = 0.5;
  s.motion = "X+";
  s.after = {1.25, -2.5, 3.0, 0.1, 0.2, 0.3};
  s.decision = "recall";
  s.reason = "force did not drop, lift \"vetoed\" (guard: lift, noise)";
  s.pose = {1, 2, -3.5, 0, 0, 0};
  s.contact_state = "two_point";
  ins.steps = {s, s};
  ins.steps[1].step = 2;
  ins.steps[1].reason = "multi\nline";
  return ins;
}

TEST(TraceCsv, FieldsWithCommasQuotesOrLineBreaksAreQuoted) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a, b"), "\"a, b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
}

TEST(TraceCsv, EveryRowHasTheHeadersFieldCount) {
  const auto rows = parse_csv(trace_csv(insertion_with_awkward_text()), "trace");
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) EXPECT_EQ(row.size(), trace_columns().size());
  EXPECT_EQ(rows[1][18], "force did not drop, lift \"vetoed\" (guard: lift, noise)");
  EXPECT_EQ(rows[1][25], "two_point");
}

TEST(TraceCsv, ReadsBackTheSteps) {
  rac::test::TempDir dir;
  CampaignReport report;
  report.insertions = {insertion_with_awkward_text()};
  write_traces(dir.path(), report);
  const auto steps = load_trace(trace_file(dir.path(), 7));
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].reason, report.insertions[0].steps[0].reason);
  EXPECT_EQ(steps[1].reason, "multi\nline");
  EXPECT_DOUBLE_EQ(steps[0].after[1], -2.5);
  EXPECT_DOUBLE_EQ(steps[0].pose[2], -3.5);
  EXPECT_EQ(steps[0].contact_state, "two_point");
}

TEST(TraceCsv, AMalformedRowIsRefusedWithItsLine) {
  rac::test::TempDir dir;
  std::string text = trace_csv(insertion_with_awkward_text());
  text += "3,1.0,X+,an,extra,row\n";
  std::ofstream(dir / "insertion-001.csv") << text;
  try {
    (void)load_trace(dir / "insertion-001.csv");
    FAIL() << "a short row was accepted";
  } catch (const TraceError& e) {
    EXPECT_NE(std::string(e.what()).find(":5: 6 fields"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_csv("a,\"open\n", "t"), TraceError);
  EXPECT_THROW((void)parse_csv("a,b\"c\n", "t"), TraceError);
}

TEST(ReportJson, NamesSchemaSoftwareHostAndGivesNullForTheSimulatedClocksLatencies) {
  CampaignReport r;
  r.campaign = "c";
  r.clock = "sim";
  r.profile = "rac";
  r.identity = identify_run(RacConfig{}, rac::test::source_dir() / "config/profiles/rac.toml", 3);
  const auto j = nlohmann::json::parse(to_json(r));
  EXPECT_EQ(j["schema_version"], kReportSchemaVersion);
  EXPECT_EQ(j["software"]["name"], "rac");
  EXPECT_TRUE(j["software"]["git_revision"].is_string());
  EXPECT_EQ(j["seed"], 3);
  EXPECT_TRUE(j["started_utc"].is_string());
  EXPECT_TRUE(j["host"]["cpus"].get<int>() >= 1);
  EXPECT_TRUE(j["host"]["preempt_rt"].is_boolean());
  EXPECT_EQ(j["config"]["sensor"]["force_limit_lb"], RacConfig{}.sensor.force_limit_lb);
  EXPECT_FALSE(j["config"]["console"].contains("token")) << "the token is a secret";
  EXPECT_TRUE(j["profile_settings"].is_object());
  EXPECT_TRUE(j["alter"]["turnaround_us"].is_null());
  EXPECT_TRUE(j["sampler"]["wakeup_latency_us"].is_null());
  EXPECT_TRUE(j["nnc"]["predict_us"].is_object()) << "the NNC is timed on the real clock";
  r.clock = "real";
  EXPECT_TRUE(nlohmann::json::parse(to_json(r))["alter"]["turnaround_us"].is_object());
}

}  // namespace
