// The check every report a test writes goes through (tests/support/report_check.hpp): a
// report as to_json() writes it passes; one broken in any of the ways the schema forbids
// fails, and a TempDir holding it fails the test that wrote it.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "rt/cell/campaign/campaign_report.hpp"
#include "tests/support/report_check.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using namespace rac::cell;
using nlohmann::json;

// A small report with one insertion and the records a sensor trip leaves.
json good_report() {
  CampaignReport r;
  r.campaign = "check";
  r.clock = "sim";
  r.profile = "rac";
  InsertionReport i;
  i.index = 1;
  i.parts = "circular-chamfered";
  i.learning = "ON";
  i.result = "sensor_fault";
  r.insertions.push_back(i);
  r.faults.push_back({FaultRecordKind::kFaultInjected,
                      1,
                      1.68,
                      "sensor-freeze",
                      std::nullopt,
                      {},
                      true,
                      "inject sensor-freeze@insertion=1,step=2:200ms"});
  r.faults.push_back({FaultRecordKind::kSafetyTrip,
                      1,
                      1.685,
                      "sensor_fault",
                      std::nullopt,
                      {"stale", "count1_stopped", "sensor_fault_latched"},
                      true,
                      "t=1.685 safety sensor_fault flags=0x428 (...)"});
  r.faults.push_back({FaultRecordKind::kLinkEvent,
                      std::nullopt,
                      2.0,
                      "late_reply",
                      17.5,
                      {},
                      false,
                      "t=2.000 link late reply: request 9 answered in 17.500 ms"});
  return json::parse(to_json(r));
}

void write(const std::filesystem::path& file, const json& j) { std::ofstream(file) << j.dump(2); }

// The check's verdict on `good_report()` changed by `edit`.
rac::test::ReportCheck check_edited(const std::function<void(json&)>& edit) {
  rac::test::TempDir d;
  json j = good_report();
  edit(j);
  write(d / "report.json", j);
  auto check = rac::test::check_reports_under(d.path());
  std::filesystem::remove(d / "report.json");  // checked here, not again by ~TempDir
  return check;
}

TEST(ReportCheck, AReportAsToJsonWritesItPasses) {
  const auto check = check_edited([](json&) {});
  EXPECT_EQ(check.reports.size(), 1u);
  EXPECT_TRUE(check.ok) << check.output;
}

TEST(ReportCheck, FaultsAsTheOldEventLogLinesFail) {
  const auto check = check_edited([](json& j) {
    j["schema_version"] = 1;
    j["faults"] = json::array({"t=1.685 safety sensor_fault flags=0x428: safe state"});
  });
  EXPECT_FALSE(check.ok);
  EXPECT_NE(check.output.find("faults"), std::string::npos) << check.output;
}

TEST(ReportCheck, ABrokenFaultRecordFails) {
  // A cause outside the vocabulary; a sensor trip without its flags; flags on a link event;
  // an injection that says it was not injected; a record without its insertion key.
  const std::vector<std::function<void(json&)>> breaks{
      [](json& j) { j["faults"][1]["cause"] = "sensor fault"; },
      [](json& j) { j["faults"][1]["flags"] = json::array(); },
      [](json& j) { j["faults"][2]["flags"] = json::array({"stale"}); },
      [](json& j) { j["faults"][0]["injected"] = false; },
      [](json& j) { j["faults"][2].erase("insertion"); },
      [](json& j) { j["insertions"][0]["result"] = "sensor-fault"; },
  };
  for (std::size_t k = 0; k < breaks.size(); ++k) {
    const auto check = check_edited(breaks[k]);
    EXPECT_FALSE(check.ok) << "break " << k << " passed:\n" << check.output;
  }
}

void leave_a_broken_report_in_a_temp_dir() {
  rac::test::TempDir d;
  json j = good_report();
  j["faults"][1]["cause"] = "bogus";
  std::filesystem::create_directories(d / "campaign");
  write(d / "campaign" / "report.json", j);
}

TEST(ReportCheck, ATempDirHoldingABrokenReportFailsTheTestThatWroteIt) {
  EXPECT_NONFATAL_FAILURE(leave_a_broken_report_in_a_temp_dir(), "does not check");
}

}  // namespace
