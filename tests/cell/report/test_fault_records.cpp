// The report's fault records, produced by the controller on the simulated cell in-process:
// an injected sensor freeze and one nobody injected (cellsim's SENSOR command sent straight
// down the supervisor line, as a real sensor would freeze) give a sensor_fault trip each,
// told apart by `injected`, with the sampler's flags as words, the insertion it hit and its
// time on the cell's clock; the log keeps each record's line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "nnc/kb_file.hpp"
#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/campaign/cell_figures.hpp"
#include "rt/cell/campaign/cellsim_links.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "rt/cell/faults/inject_spec.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using namespace rac::cell;

const FaultRecord* find(const std::vector<FaultRecord>& records, FaultRecordKind kind,
                        const std::string& cause, int insertion) {
  for (const auto& r : records) {
    if (r.kind == kind && r.cause == cause && r.insertion == insertion) return &r;
  }
  return nullptr;
}

bool has(const std::vector<std::string>& words, const std::string& w) {
  return std::find(words.begin(), words.end(), w) != words.end();
}

std::string all(const std::vector<FaultRecord>& records) {
  std::string out;
  for (const auto& r : records)
    out += "  " + std::string(to_string(r.kind)) + ": " + r.detail + "\n";
  return out;
}

TEST(FaultRecords, AnInjectedFreezeIsAnInjectedSensorFaultAndAFreezeNobodyInjectedIsSpurious) {
  rac::test::TempDir dir;
  const auto config_dir = rac::test::source_dir() / "config";
  const RacConfig config = load_rac_config(config_dir / "rac.toml");
  const CellProfile profile = load_profile(profile_path(config_dir, config.nnc.profile));
  const auto kb =
      rac::nnc::load_knowledge_base(config_dir / config.nnc.kb, profile.learning.kb_capacity);
  CellsimLinks sim({config_dir, "circular-chamfered", 3, "sim", dir / "cellsim.log"}, config);
  CampaignReport report;
  report.campaign = "fault-records";
  std::vector<std::string> log;
  {
    CellController cell(config, profile, kb, sim.take_links(), dir / "out");
    const InsertionPlan plan{
        "circular-chamfered", {0.4, -0.3, 0.0}, rac::nnc::LearningState::kOn, ""};
    {
      const auto participant = cell.join_lockstep();
      cell.start();
      ASSERT_TRUE(cell.supervisor("CALIBRATE").ok);
      cell.inject(parse_inject_spec("sensor-freeze@insertion=1,step=2:200ms"));
      report.insertions.push_back(cell.insert(plan, 1));
      (void)cell.reset();
      // Between insertions, a freeze the controller did not inject.
      ASSERT_TRUE(cell.supervisor("SENSOR FREEZE 200.000").ok);
      report.insertions.push_back(cell.insert(plan, 2));
      fill_figures(report, cell.figures());
    }
    log = cell.event_log();
    cell.stop();
  }
  sim.stop();
  const auto& faults = report.faults;
  ASSERT_EQ(report.insertions.size(), 2u);
  EXPECT_EQ(report.insertions[0].result, "sensor_fault") << all(faults);
  EXPECT_EQ(report.insertions[1].result, "sensor_fault") << all(faults);

  const FaultRecord* sent = find(faults, FaultRecordKind::kFaultInjected, "sensor-freeze", 1);
  ASSERT_NE(sent, nullptr) << all(faults);
  EXPECT_TRUE(sent->injected);

  const FaultRecord* injected = find(faults, FaultRecordKind::kSafetyTrip, "sensor_fault", 1);
  ASSERT_NE(injected, nullptr) << all(faults);
  EXPECT_TRUE(injected->injected) << injected->detail;
  EXPECT_TRUE(has(injected->flags, "stale")) << injected->detail;
  EXPECT_TRUE(has(injected->flags, "count1_stopped")) << injected->detail;
  EXPECT_TRUE(has(injected->flags, "sensor_fault_latched")) << injected->detail;
  EXPECT_FALSE(injected->value.has_value());
  EXPECT_GE(injected->time_s, sent->time_s);

  const FaultRecord* spurious = find(faults, FaultRecordKind::kSafetyTrip, "sensor_fault", 2);
  ASSERT_NE(spurious, nullptr) << all(faults);
  EXPECT_FALSE(spurious->injected) << spurious->detail;
  EXPECT_TRUE(has(spurious->flags, "stale")) << spurious->detail;
  EXPECT_GT(spurious->time_s, injected->time_s);
  EXPECT_NE(spurious->detail.find("not injected"), std::string::npos) << spurious->detail;
  EXPECT_EQ(
      std::count_if(faults.begin(), faults.end(),
                    [](const FaultRecord& r) { return r.kind == FaultRecordKind::kSafetyTrip; }),
      2)
      << all(faults);

  // Every record's line is in the log (the console's `faults`), the log has more besides.
  for (const auto& r : faults) {
    EXPECT_NE(std::find(log.begin(), log.end(), r.detail), log.end()) << r.detail;
  }
  EXPECT_GT(log.size(), faults.size());

  // The report as written: TempDir checks it against docs/report.schema.json.
  write_file_atomically(dir / "report.json", to_json(report));
}

}  // namespace
