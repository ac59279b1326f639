// The controller on its own, with ports a test hands it (no cellsim, no processes): a JR3 data
// area in the test's memory, pty pairs nobody answers for the ALTER and supervisor lines, and
// either a fake scenario port that counts what it is asked or the hardware's, which refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include "io/jr3/memory_map.hpp"
#include "nnc/kb_file.hpp"
#include "rt/cell/console/console_params_text.hpp"
#include "rt/cell/console/console_status_text.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "rt/core/clock.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::cell {
namespace {

class FakeScenario final : public ScenarioPort {
 public:
  explicit FakeScenario(int& staged) : staged_(staged) {}
  std::string fault_refusal() const override { return ""; }
  void stage(const InsertionPlan&) override { ++staged_; }
  ScenarioReply home() override { return {true, "HOME", "", 0}; }
  ScenarioReply val_fault(const InjectSpec& s, std::uint64_t) override {
    return {true, "VAL fault " + s.text, "", 0};
  }
  ScenarioReply sensor_fault(const InjectSpec& s,
                             const std::function<void(const std::string&)>& before) override {
    if (before) before(s.text);
    return {true, "sensor fault " + s.text, "", 0};
  }
  ScenarioReply clear_val_faults() override { return {true, "FAULT CLEAR", "", 0}; }
  std::optional<std::uint64_t> val_session_cycle() override { return std::nullopt; }
  ContactProbe* contact_probe() override { return nullptr; }

 private:
  int& staged_;
};

// A cell on the real clock over ports of the test's own.
struct TestCell {
  explicit TestCell(ScenarioFactory scenario = {}) {
    const auto config_dir = test::source_dir() / "config";
    const RacConfig config = load_rac_config(config_dir / "rac.toml");
    const CellProfile profile = load_profile(profile_path(config_dir, config.nnc.profile));
    const auto kb =
        nnc::load_knowledge_base(config_dir / config.nnc.kb, profile.learning.kb_capacity);
    CellLinks links{&rt::real_clock(),
                    jr3::DataArea(words.data()),
                    val::SerialLine::open({alter.slave_path(), config.alter.baud}),
                    val::SerialLine::open({supervisor.slave_path(), config.supervisor.baud}),
                    std::move(scenario),
                    -1};
    cell = std::make_unique<CellController>(config, profile, kb, std::move(links), dir / "out");
  }
  [[nodiscard]] bool logged(const std::string& prefix) const {
    const auto log = cell->event_log();
    return std::any_of(log.begin(), log.end(),
                       [&](const std::string& l) { return l.rfind(prefix, 0) == 0; });
  }

  test::TempDir dir;
  std::array<std::uint32_t, jr3::kDataAreaWords> words{};
  val::PtyPair alter, supervisor;  // nobody answers on the far ends
  std::unique_ptr<CellController> cell;
};

std::string inject_error(CellController& cell, const std::string& spec) {
  try {
    cell.inject(parse_inject_spec(spec));
  } catch (const InjectSpecError& e) {
    return e.what();
  }
  return "";
}

TEST(CellController, StartsItsLoopsFeedsTheDrainAndStops) {
  TestCell t;
  std::mutex m;
  std::condition_variable cv;
  int beats = 0;
  t.cell->set_heartbeat([&] {
    std::lock_guard lock(m);
    ++beats;
    cv.notify_all();
  });
  (void)t.cell->start();
  EXPECT_TRUE(t.logged("started: sampler ")) << "no start-up line in the event log";
  bool beat = false;
  {
    // The drain beats once the sampler loop has advanced: both threads run.
    std::unique_lock lock(m);
    beat = cv.wait_for(lock, std::chrono::seconds(30), [&] { return beats > 0; });
  }
  t.cell->stop();  // before any return: the heartbeat signals this test's cv
  ASSERT_TRUE(beat) << "the drain never saw the sampler advance";
  const std::uint64_t samples = t.cell->figures().sampler.samples;
  EXPECT_GT(samples, 0u);
  t.cell->stop();                                         // idempotent
  EXPECT_EQ(t.cell->figures().sampler.samples, samples);  // the loop has ended
}

TEST(CellController, TheHardwarePortRefusesScenarioCommandsWithTheReason) {
  TestCell t;  // no scenario factory: the hardware's port
  const ScenarioReply home = t.cell->scenario().home();
  EXPECT_FALSE(home.ok);
  EXPECT_EQ(home.error, "the hardware cell cannot home the arm (it needs the simulated cell)");
  EXPECT_EQ(inject_error(*t.cell, "sensor-freeze@insertion=1,step=2:50ms"),
            "sensor-freeze@insertion=1,step=2:50ms: needs the simulated cell");
  EXPECT_EQ(inject_error(*t.cell, "drop-request@cycle=100"),
            "drop-request@cycle=100: needs the simulated cell");
  EXPECT_FALSE(t.logged("planned sensor-freeze"));
  // A host-side fault acts on any links.
  EXPECT_EQ(inject_error(*t.cell, "nnc-stall@insertion=1,step=2:5ms"), "");
  EXPECT_TRUE(t.logged("planned nnc-stall@insertion=1,step=2:5ms"));
}

TEST(CellController, AScenarioPortThatInjectsTakesTheSimulatorsFaults) {
  int staged = 0;
  TestCell t([&staged](SupervisorCall) { return std::make_unique<FakeScenario>(staged); });
  EXPECT_EQ(inject_error(*t.cell, "sensor-freeze@insertion=1,step=2:50ms"), "");
  EXPECT_TRUE(t.logged("planned sensor-freeze@insertion=1,step=2:50ms"));
  EXPECT_TRUE(t.cell->scenario().home().ok);
}

TEST(CellController, AnInsertionInTheSafeStateIsRefusedBeforeTheSceneIsSet) {
  int staged = 0;
  TestCell t([&staged](SupervisorCall) { return std::make_unique<FakeScenario>(staged); });
  t.cell->safety().trip(SafetyCause::kOperatorStop, t.cell->clock().now());
  const InsertionPlan plan{"circular-chamfered", {0.4, -0.3, 0.0}, nnc::LearningState::kOn, ""};
  const InsertionReport r = t.cell->insert(plan, 1);
  EXPECT_EQ(r.result, "stopped");  // the safety table's word for an operator stop
  EXPECT_EQ(r.comment.rfind("safe state before the insertion: ", 0), 0u) << r.comment;
  EXPECT_EQ(staged, 0);  // the parts were not touched
}

TEST(CellController, RunTimeParametersAreCheckedAndKept) {
  TestCell t;
  EXPECT_EQ(set_param(*t.cell, "max_steps", 0.5), "max_steps must be a whole number 1..100000");
  EXPECT_EQ(set_param(*t.cell, "end_depth_mm", 2.5), "");
  EXPECT_EQ(get_param(*t.cell, "end_depth_mm"), std::to_string(2.5));
  EXPECT_EQ(t.cell->insertion_params().end_depth_mm, 2.5);
  EXPECT_EQ(set_param(*t.cell, "speed", 1), "unknown parameter speed");
  EXPECT_EQ(get_param(*t.cell, "speed"), "unknown");
}

TEST(CellController, TheStatusLineIsMadeFromTheControllersFigures) {
  TestCell t;
  const std::string line = status_line(*t.cell);
  EXPECT_EQ(line.rfind("clock=real profile=" + t.cell->profile().name + " kb=", 0), 0u) << line;
  EXPECT_NE(line.find(" learning=ON safety="), std::string::npos) << line;
  EXPECT_NE(line.find(" alter_cycles=0 repeated=0 aborts=0 threads="), std::string::npos) << line;
  EXPECT_EQ(line.find("simulator_threads="), std::string::npos) << line;  // no simulator
  t.cell->set_learning(nnc::LearningState::kOff);
  EXPECT_NE(status_line(*t.cell).find(" learning=OFF "), std::string::npos);
  EXPECT_NE(latency_line(*t.cell).find("alter_deadline: met=0 near_misses=0 late=0; "),
            std::string::npos);
}

}  // namespace
}  // namespace rac::cell
