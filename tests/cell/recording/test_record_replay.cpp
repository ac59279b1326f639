// A simulated insertion recorded (the cell, cellsim and the lock-step clock, as `rac run
// --record` runs them) and replayed through `jr3sim --replay` and a Sampler: every cycle's
// filtered wrench comes out bit for bit the same (rt/cell/recording/replay_check.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "io/jr3/csv_replay.hpp"
#include "nnc/kb_file.hpp"
#include "rt/cell/campaign/cellsim_links.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/console/console_params_text.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "rt/cell/recording/replay_check.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using namespace rac::cell;

struct Recorded {
  RecordingSummary summary;
  InsertionReport report;
};

// One insertion on the simulated cell with the sampler at 8 kHz (one cycle per DSP sample),
// recorded from the sampler's first cycle.
Recorded record_one_insertion(const rac::test::TempDir& dir) {
  const auto config_dir = rac::test::source_dir() / "config";
  RacConfig config = load_rac_config(config_dir / "rac.toml");
  config.sensor.sim_rate_hz = 8000;
  const CellProfile profile = load_profile(profile_path(config_dir, config.nnc.profile));
  const auto kb =
      rac::nnc::load_knowledge_base(config_dir / config.nnc.kb, profile.learning.kb_capacity);
  CellsimLinks sim({config_dir, "circular-chamfered", 3, "sim", dir / "cellsim.log"}, config);
  CellController cell(config, profile, kb, sim.take_links(), dir / "out");
  (void)cell.recorder().start(dir / "rec");
  Recorded r;
  {
    const auto participant = cell.join_lockstep();
    cell.start();
    EXPECT_TRUE(cell.supervisor("CALIBRATE").ok);
    EXPECT_EQ(set_param(cell, "end_depth_mm", 1.0), "");  // a short insertion: ~30 moves
    r.report =
        cell.insert({"circular-chamfered", {0.4, -0.3, 0.0}, rac::nnc::LearningState::kOn, ""}, 1);
  }
  r.summary = cell.recorder().stop();
  cell.stop();
  sim.stop();
  return r;
}

// One recording for the suite: an insertion at 8 kHz costs a few seconds of real time.
class RecordReplay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<rac::test::TempDir>();
    rec_ = std::make_unique<Recorded>(record_one_insertion(*dir_));
  }
  static void TearDownTestSuite() {
    rec_.reset();
    dir_.reset();
  }
  static std::unique_ptr<rac::test::TempDir> dir_;
  static std::unique_ptr<Recorded> rec_;
};
std::unique_ptr<rac::test::TempDir> RecordReplay::dir_;
std::unique_ptr<Recorded> RecordReplay::rec_;

TEST_F(RecordReplay, ARecordedSimulatedInsertionReplaysBitForBitThroughJr3simAndTheSampler) {
  const Recorded& rec = *rec_;
  const rac::test::TempDir& dir = *dir_;
  ASSERT_TRUE(rec.summary.error.empty()) << rec.summary.error;
  ASSERT_TRUE(std::filesystem::is_regular_file(rec.summary.file)) << rec.summary.file;
  EXPECT_GT(rec.report.total_motions, 0) << "the insertion moved nothing: " << rec.report.result;
  EXPECT_EQ(rec.summary.counts.first_seq, 0u);
  EXPECT_EQ(rec.summary.counts.dropped, 0u);
  EXPECT_GT(rec.summary.counts.rows, 8000u);  // more than a second of 8 kHz samples
  for (const auto& e : std::filesystem::directory_iterator(dir / "rec")) {
    EXPECT_EQ(e.path().extension(), ".csv") << "left behind: " << e.path();  // no .part
  }

  const ReplayComparison c = replay_recording(rec.summary.file, rac::test::bin_dir() / "jr3sim");
  std::cout << describe(c) << std::endl;
  EXPECT_EQ(c.exact_not_expected, "");
  EXPECT_GE(c.tares, 1u) << "the insertion's bias is part of what must replay";
  EXPECT_EQ(c.replayed, rec.summary.counts.rows);
  EXPECT_TRUE(c.exact()) << describe(c);
}

// The comparison is not a test that cannot fail: one changed digit in one recorded output is
// found, on that row.
TEST_F(RecordReplay, AChangedRecordedValueIsFoundOnItsRow) {
  const Recorded& rec = *rec_;
  const rac::test::TempDir& dir = *dir_;
  ASSERT_TRUE(std::filesystem::is_regular_file(rec.summary.file));
  std::ifstream in(rec.summary.file);
  const auto edited = dir / "edited.csv";
  std::ofstream out(edited);
  std::string line;
  int data_row = -1;
  const int target = 5000;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#' && line.rfind("seq,", 0) != 0 && ++data_row == target) {
      line += "1";  // out_mz gains a last digit: a different double
    }
    out << line << "\n";
  }
  out.close();
  const ReplayComparison c = replay_recording(edited, rac::test::bin_dir() / "jr3sim");
  EXPECT_FALSE(c.exact());
  ASSERT_TRUE(c.first_mismatch.has_value()) << describe(c);
  EXPECT_EQ(*c.first_mismatch, static_cast<std::uint64_t>(target));
  EXPECT_EQ(c.wrench_equal, c.rows - 1);
}

// A jr3sim that dies is told from a slow one by its process: the replay says it exited, at
// once, rather than waiting out a real-time limit (which a loaded machine can also exceed).
TEST_F(RecordReplay, AJr3simThatExitsIsReportedAsExitedNotAsSlow) {
  ASSERT_TRUE(std::filesystem::is_regular_file(rec_->summary.file));
  try {
    (void)replay_recording(rec_->summary.file, "/bin/false");
    FAIL() << "a replay through /bin/false returned";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("jr3sim ended (exit 1) before it created its area"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
