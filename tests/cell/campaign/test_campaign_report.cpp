#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rt/cell/campaign/campaign_plan.hpp"
#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/insertion/insertion_procedure.hpp"
#include "rt/cell/sampler/wrench_sample.hpp"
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
  // The lock-step clock gives no turnaround or wake-up latency: null, not 0 (schema).
  EXPECT_TRUE(j["alter"]["turnaround_us"].is_null());
  EXPECT_TRUE(j["sampler"]["wakeup_latency_us"].is_null());
  r.clock = "real";
  const auto real = nlohmann::json::parse(to_json(r));
  EXPECT_TRUE(real["alter"]["turnaround_us"].contains("p999"));
  EXPECT_TRUE(real["sampler"]["wakeup_latency_us"].contains("max"));
  r.clock = "sim";
  EXPECT_TRUE(j["rt"].contains("preempt_rt"));
  std::ostringstream table;
  print_table(table, r);
  EXPECT_NE(table.str().find("(-0.80, -0.40, 0.00)"), std::string::npos);
}

TEST(CampaignReport, FaultsAreRecordsWithNullForWhatTheyDoNotHave) {
  CampaignReport r;
  r.campaign = "c";
  r.clock = "sim";
  r.profile = "rac";
  r.faults.push_back({FaultRecordKind::kSafetyTrip, 2, 3.5, "sensor_fault", std::nullopt,
                      sample_flag_words(sample_flag::kStale | sample_flag::kCount1Stopped |
                                        sample_flag::kSensorFault),
                      false, "t=3.500 safety sensor_fault ..."});
  r.faults.push_back({FaultRecordKind::kLinkEvent,
                      std::nullopt,
                      4.0,
                      "late_reply",
                      17.25,
                      {},
                      false,
                      "t=4.000 link late reply"});
  const auto j = nlohmann::json::parse(to_json(r));
  ASSERT_EQ(j["faults"].size(), 2u);
  const auto& trip = j["faults"][0];
  EXPECT_EQ(trip["kind"], "safety_trip");
  EXPECT_EQ(trip["insertion"], 2);
  EXPECT_EQ(trip["cause"], "sensor_fault");
  EXPECT_TRUE(trip["value"].is_null());
  EXPECT_EQ(trip["flags"], nlohmann::json({"stale", "count1_stopped", "sensor_fault_latched"}));
  EXPECT_EQ(trip["injected"], false);
  const auto& link = j["faults"][1];
  EXPECT_TRUE(link["insertion"].is_null());
  EXPECT_DOUBLE_EQ(link["value"].get<double>(), 17.25);
  EXPECT_TRUE(link["flags"].empty());
  EXPECT_EQ(j["schema_version"], kReportSchemaVersion);
}

TEST(SampleFlagWords, NameEachSetBitInTheOrderTheTextDoesAndKeepUnknownBits) {
  using namespace sample_flag;
  EXPECT_TRUE(sample_flag_words(0).empty());
  EXPECT_EQ(sample_flag_words(kSaturated | kSensorFault | kNewData),
            (std::vector<std::string>{"saturated", "new_data", "sensor_fault_latched"}));
  EXPECT_EQ(describe_sample_flags(kSaturated | kSensorFault | kNewData),
            "saturated + new_data + sensor_fault (latched)");
  EXPECT_EQ(describe_sample_flags(kStale | kCount1Stopped | kCountXStopped | kSensorFault),
            "stale (count1 stopped, count_x stopped) + sensor_fault (latched)");
  EXPECT_EQ(sample_flag_words(1u << 20), (std::vector<std::string>{"unknown_0x100000"}));
}

TEST(CampaignReport, AtomicWriteReplacesTheWholeFileAndLeavesNoTemporary) {
  rac::test::TempDir d;
  const auto f = d / "atomic.txt";  // not a report: TempDir checks every report.json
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

namespace {

InsertionReport make_insertion(int index, std::array<double, 3> offset, const std::string& learning,
                               const std::string& result, int alignment, int total,
                               double mean_force = 0, double max_force = 0) {
  InsertionReport i;
  i.index = index;
  i.parts = "circular-chamfered";
  i.offset = offset;
  i.learning = learning;
  i.result = result;
  i.alignment_motions = alignment;
  i.total_motions = total;
  i.mean_force_lb = mean_force;
  i.max_force_lb = max_force;
  return i;
}

CampaignReport make_report(const std::string& profile) {
  CampaignReport r;
  r.campaign = "circular-chamfered";
  r.clock = "sim";
  r.profile = profile;
  return r;
}

// 2 x (-0.8, -0.4) ON, 2 x (-2.5, -2.5) ON, 1 x (-2.5, -2.5) OFF.
CampaignReport three_groups(const std::string& profile) {
  CampaignReport r = make_report(profile);
  r.insertions = {make_insertion(1, {-0.8, -0.4, 0}, "ON", "ok", 2, 30, 1.0, 3.0),
                  make_insertion(2, {-0.8, -0.4, 0}, "ON", "ok", 4, 34, 2.0, 5.0),
                  make_insertion(3, {-2.5, -2.5, 0}, "ON", "timeout", 40, 200, 4.0, 14.0),
                  make_insertion(4, {-2.5, -2.5, 0}, "ON", "force_limit", 10, 20, 6.0, 15.5),
                  make_insertion(5, {-2.5, -2.5, 0}, "OFF", "ok", 9, 39, 3.0, 9.0)};
  return r;
}

}  // namespace

TEST(CampaignSummary, GroupsConsecutiveInsertionsWithTheSameOffsetAndLearningState) {
  const CampaignSummary s = summarise(three_groups("original"));
  EXPECT_EQ(s.grouped_by, "group");
  ASSERT_EQ(s.groups.size(), 3u);
  EXPECT_EQ(s.groups[0].name, "(-0.80, -0.40, 0.00) ON");
  EXPECT_EQ(s.groups[1].name, "(-2.50, -2.50, 0.00) ON");
  EXPECT_EQ(s.groups[2].name, "(-2.50, -2.50, 0.00) OFF");
  const GroupSummary& g = s.groups[1];
  EXPECT_EQ(g.first_index, 3);
  EXPECT_EQ(g.last_index, 4);
  EXPECT_EQ(g.insertions, 2);
  EXPECT_EQ(g.successes, 0);
  EXPECT_DOUBLE_EQ(g.success_rate, 0.0);
  EXPECT_EQ(g.failures, (std::map<std::string, int>{{"force_limit", 1}, {"timeout", 1}}));
  EXPECT_DOUBLE_EQ(g.mean_alignment_motions, 25.0);
  EXPECT_DOUBLE_EQ(g.mean_total_motions, 110.0);
  EXPECT_DOUBLE_EQ(g.mean_force_lb, 5.0);
  EXPECT_DOUBLE_EQ(g.mean_max_force_lb, 14.75);
  EXPECT_DOUBLE_EQ(g.max_force_lb, 15.5);
  EXPECT_EQ(s.overall.insertions, 5);
  EXPECT_EQ(s.overall.successes, 3);
  EXPECT_DOUBLE_EQ(s.overall.success_rate, 0.6);
  EXPECT_DOUBLE_EQ(s.overall.mean_alignment_motions, 13.0);
}

TEST(CampaignSummary, TheSameConditionsAfterOthersStartANewGroup) {
  CampaignReport r = make_report("original");
  r.insertions = {make_insertion(1, {0, 0, 0}, "ON", "ok", 1, 10),
                  make_insertion(2, {1, 0, 0}, "ON", "ok", 1, 10),
                  make_insertion(3, {0, 0, 0}, "ON", "ok", 1, 10)};
  r.insertions[2].parts = "square-chamfered";  // other parts: named in the group
  const auto s = summarise(r);
  ASSERT_EQ(s.groups.size(), 3u);
  EXPECT_EQ(s.groups[0].name, "(0.00, 0.00, 0.00) ON circular-chamfered");
  EXPECT_EQ(s.groups[2].name, "(0.00, 0.00, 0.00) ON square-chamfered");
}

TEST(CampaignSummary, RandomCampaignsAreSummarisedPerEnvelope) {
  CampaignReport r = make_report("rac");
  r.campaign = "random";
  const std::vector<std::pair<std::string, std::string>> runs{
      {"original", "ok"},       {"original", "ok"},        {"original", "timeout"},
      {"beyond", "ok"},         {"beyond", "oscillation"}, {"beyond", "oscillation"},
      {"beyond", "force_limit"}};
  int index = 0;
  for (const auto& [envelope, result] : runs) {
    ++index;
    auto i = make_insertion(index, {0.1 * index, -0.1 * index, 0}, "ON", result, index, 10 * index,
                            1, index);
    i.envelope = envelope;
    r.insertions.push_back(i);
  }
  const auto s = summarise(r);
  EXPECT_EQ(s.grouped_by, "envelope");
  ASSERT_EQ(s.groups.size(), 2u);
  EXPECT_EQ(s.groups[0].name, "original");
  EXPECT_EQ(s.groups[0].insertions, 3);
  EXPECT_EQ(s.groups[0].successes, 2);
  EXPECT_NEAR(s.groups[0].success_rate, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(s.groups[0].failures, (std::map<std::string, int>{{"timeout", 1}}));
  EXPECT_DOUBLE_EQ(s.groups[0].mean_alignment_motions, 2.0);
  EXPECT_EQ(s.groups[1].name, "beyond");
  EXPECT_EQ(s.groups[1].successes, 1);
  EXPECT_EQ(s.groups[1].failures,
            (std::map<std::string, int>{{"force_limit", 1}, {"oscillation", 2}}));
  EXPECT_DOUBLE_EQ(s.groups[1].mean_total_motions, 55.0);
  EXPECT_DOUBLE_EQ(s.groups[1].max_force_lb, 7.0);

  const auto j = nlohmann::json::parse(to_json(r));
  EXPECT_EQ(j["insertions"][0]["envelope"], "original");
  EXPECT_EQ(j["insertions"][6]["envelope"], "beyond");
  EXPECT_EQ(j["summary"]["grouped_by"], "envelope");
  const auto& beyond = j["summary"]["groups"][1];
  EXPECT_EQ(beyond["name"], "beyond");
  EXPECT_TRUE(beyond["insertions"].is_number_integer());
  EXPECT_EQ(beyond["successes"], 1);
  EXPECT_DOUBLE_EQ(beyond["success_rate"].get<double>(), 0.25);
  EXPECT_EQ(beyond["failures"]["oscillation"], 2);
  for (const char* k : {"mean_alignment_motions", "mean_exploration_motions", "mean_total_motions",
                        "mean_force_lb", "max_force_lb"}) {
    EXPECT_TRUE(beyond[k].is_number()) << k;
  }

  std::ostringstream table;
  print_table(table, r);
  EXPECT_NE(table.str().find("envelope"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("25.0%"), std::string::npos) << table.str();
  EXPECT_NE(table.str().find("force_limit 1, oscillation 2"), std::string::npos) << table.str();
}

TEST(CampaignSummary, TheShippedRandomCampaignNamesEveryInsertionsEnvelope) {
  const auto plan = load_campaign(rac::test::source_dir() / "config" / "campaigns" / "random.toml");
  CampaignReport r = make_report("original");
  for (std::size_t k = 0; k < plan.insertions.size(); ++k) {
    r.insertions.push_back(report_for(plan.insertions[k], static_cast<int>(k + 1)));
  }
  const auto j = nlohmann::json::parse(to_json(r));
  std::map<std::string, int> per_envelope;
  for (const auto& ins : j["insertions"]) ++per_envelope[ins.at("envelope").get<std::string>()];
  EXPECT_EQ(per_envelope, (std::map<std::string, int>{{"beyond", 200}, {"original", 200}}));
  ASSERT_EQ(j["summary"]["groups"].size(), 2u);
  EXPECT_EQ(j["summary"]["groups"][0]["name"], "original");
  EXPECT_EQ(j["summary"]["groups"][0]["insertions"], 200);
}

TEST(CampaignReportFile, ReadsBackWhatItWrote) {
  CampaignReport r = three_groups("rac");
  r.insertions[1].exploration_motions = 7;
  r.insertions[1].kb_size = 14;
  r.insertions[1].envelope = "original";
  const CampaignReport back = parse_report(to_json(r), "mem.json");
  EXPECT_EQ(back.campaign, "circular-chamfered");
  EXPECT_EQ(back.profile, "rac");
  EXPECT_EQ(back.clock, "sim");
  ASSERT_EQ(back.insertions.size(), 5u);
  const auto& i = back.insertions[1];
  EXPECT_EQ(i.index, 2);
  EXPECT_EQ(i.offset, (std::array<double, 3>{-0.8, -0.4, 0}));
  EXPECT_EQ(i.learning, "ON");
  EXPECT_EQ(i.result, "ok");
  EXPECT_EQ(i.alignment_motions, 4);
  EXPECT_EQ(i.exploration_motions, 7);
  EXPECT_EQ(i.total_motions, 34);
  EXPECT_EQ(i.kb_size, 14);
  EXPECT_EQ(i.envelope, "original");
  EXPECT_DOUBLE_EQ(i.max_force_lb, 5.0);
}

TEST(CampaignReportFile, ErrorsNameTheSourceTheKeyAndTheProblem) {
  const auto message = [](const std::string& text) {
    try {
      (void)parse_report(text, "x.json");
    } catch (const ReportError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_TRUE(message("{\"campaign\": 1").starts_with("x.json: not JSON (")) << message("{");
  EXPECT_EQ(message("[]"), "x.json: (top level): must be an object (a campaign report)");
  EXPECT_EQ(message(R"({"profile": "rac", "insertions": []})"), "x.json: campaign: missing");
  EXPECT_EQ(message(R"({"campaign": "c", "profile": "rac", "insertions": []})"),
            "x.json: insertions: is empty: nothing to compare");
  const std::string one =
      R"({"campaign": "c", "profile": "rac", "insertions": [{"index": 1, "offset": [0, 0, 0],
      "learning": "ON", "result": "ok", "alignment_motions": 2.5, "total_motions": 3}]})";
  EXPECT_EQ(message(one), "x.json: insertions[1].alignment_motions: must be an integer");
  const std::string no_offset =
      R"({"campaign": "c", "profile": "rac", "insertions": [{"index": 1, "offset": [0, 0],
      "learning": "ON", "result": "ok", "alignment_motions": 2, "total_motions": 3}]})";
  EXPECT_EQ(message(no_offset), "x.json: insertions[1].offset: must be [dx, dy, drz]");
  rac::test::TempDir d;
  EXPECT_THROW((void)load_report(d / "missing.json"), ReportError);
}

TEST(CampaignComparison, SummarisesBothReportsPerGroupAndTheirRatios) {
  CampaignReport a = three_groups("original");
  CampaignReport b = three_groups("rac");
  b.insertions[2].result = "ok";
  b.insertions[2].alignment_motions = 10;  // group 2: (10 + 10) / 2 = 10 vs 25
  b.insertions[2].total_motions = 60;
  const auto c = compare_reports(a, "a.json", b, "b.json");
  EXPECT_EQ(c.campaign, "circular-chamfered");
  EXPECT_EQ(c.insertions, 5u);
  EXPECT_TRUE(c.notes.empty());
  ASSERT_EQ(c.groups.size(), 3u);
  EXPECT_EQ(c.groups[1].a.successes, 0);
  EXPECT_EQ(c.groups[1].b.successes, 1);
  EXPECT_DOUBLE_EQ(
      *ratio(c.groups[1].b.mean_alignment_motions, c.groups[1].a.mean_alignment_motions), 0.4);
  EXPECT_EQ(c.overall.a.insertions, 5);
  EXPECT_FALSE(ratio(3.0, 0.0).has_value());

  std::ostringstream out;
  print_comparison(out, a, "a.json", b, "b.json", c);
  EXPECT_NE(out.str().find("A: profile original (a.json"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("(-2.50, -2.50, 0.00) OFF"), std::string::npos) << out.str();
  EXPECT_NE(
      out.str().find("timeout         40    0   200  14.00 | ok              10    0    60  14.00"),
      std::string::npos)
      << out.str();
}

TEST(CampaignComparison, RefusesReportsOfDifferentCampaigns) {
  CampaignReport a = three_groups("original");
  CampaignReport b = three_groups("rac");
  b.campaign = "square-chamfered";
  try {
    (void)compare_reports(a, "a.json", b, "b.json");
    FAIL() << "compared different campaigns";
  } catch (const ReportError& e) {
    EXPECT_EQ(std::string(e.what()),
              "b.json: campaign 'square-chamfered' is not a.json's campaign 'circular-chamfered': "
              "reports of different campaigns cannot be compared");
  }
  b.campaign = a.campaign;
  b.insertions[4].learning = "ON";
  try {
    (void)compare_reports(a, "a.json", b, "b.json");
    FAIL() << "compared insertions run under other conditions";
  } catch (const ReportError& e) {
    EXPECT_NE(std::string(e.what()).find("b.json: insertion 5 was run under other conditions than "
                                         "in a.json (learning OFF vs ON)"),
              std::string::npos)
        << e.what();
  }
}

TEST(CampaignComparison, ComparesTheCommonInsertionsWhenOneReportRanFewer) {
  CampaignReport a = three_groups("original");
  CampaignReport b = three_groups("rac");
  b.insertions.resize(3);  // e.g. --insertions 3
  const auto c = compare_reports(a, "a.json", b, "b.json");
  EXPECT_EQ(c.insertions, 3u);
  ASSERT_EQ(c.groups.size(), 2u);
  EXPECT_EQ(c.groups[1].a.insertions, 1);
  ASSERT_EQ(c.notes.size(), 1u);
  EXPECT_EQ(c.notes[0], "a.json has 5 insertions, b.json has 3: the first 3 are compared");
}
