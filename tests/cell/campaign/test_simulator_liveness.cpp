// On the simulated clock no real-time wait may decide an outcome (issue #14): a simulated cell
// that is slow in real time is waited for as long as its process lives, and one that is dead
// is reported at once, naming its process. These run the controller and a real cellsim in this
// process (cellsim is our child) and stall the simulator with signals, synchronised on events:
// the stop is confirmed by waitid(WSTOPPED), the host's decision to wait by its logged event.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "io/val/val_error.hpp"
#include "nnc/kb_file.hpp"
#include "rt/cell/campaign/campaign_loop.hpp"
#include "rt/cell/campaign/campaign_runner.hpp"
#include "rt/cell/campaign/cellsim_links.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/console/console_params_text.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using namespace rac::cell;

enum class Stall { kNone, kStopAfterTheFirstInsertion, kKillInTheFirstInsertion };

// After the first insertion, stops cellsim (SIGSTOP) and waits until it is stopped; resumes it
// (SIGCONT) when the host says it waits for the live simulator rather than timing out.
class Staller final : public CellObserver {
 public:
  Staller(pid_t simulator, Stall how) : pid_(simulator), how_(how) {}
  void on_sample(const WrenchSample&) noexcept override {}
  void on_step(const StepView&) override {
    if (how_ != Stall::kKillInTheFirstInsertion || killed_.exchange(true)) return;
    ASSERT_EQ(::kill(pid_, SIGKILL), 0);
    siginfo_t info{};
    ASSERT_EQ(::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOWAIT), 0);
  }
  void on_event(const std::string& line) override {
    if (stopped_ && line.find("is alive: waiting for it") != std::string::npos) {
      waited_ = true;
      resume();
    }
  }
  void on_insertion(const InsertionReport& report) override {
    if (how_ == Stall::kNone || report.index != 1) return;
    ASSERT_EQ(::kill(pid_, SIGSTOP), 0);
    siginfo_t info{};
    ASSERT_EQ(::waitid(P_PID, static_cast<id_t>(pid_), &info, WSTOPPED | WNOWAIT), 0);
    stopped_ = true;
  }
  void resume() {
    if (stopped_ && !resumed_.exchange(true)) (void)::kill(pid_, SIGCONT);
  }
  [[nodiscard]] bool waited() const { return waited_; }

 private:
  pid_t pid_;
  Stall how_;
  std::atomic<bool> stopped_{false}, waited_{false}, resumed_{false}, killed_{false};
};

struct Loaded {
  std::filesystem::path config_dir = rac::test::source_dir() / "config";
  RacConfig config = load_rac_config(config_dir / "rac.toml");
  CellProfile profile = load_profile(profile_path(config_dir, config.nnc.profile));
  rac::nnc::KnowledgeBase kb =
      rac::nnc::load_knowledge_base(config_dir / config.nnc.kb, profile.learning.kb_capacity);
};

struct Outcome {
  CampaignReport report;
  bool waited = false;
};

// Two short insertions on the lock-step cell, the host's supervisor timeout `timeout_s`.
Outcome two_insertions(Stall stall, double timeout_s = 0.2) {
  rac::test::TempDir dir;
  Loaded l;
  l.config.supervisor.timeout_s = timeout_s;
  CellsimLinks sim({l.config_dir, "circular-chamfered", 3, "sim", dir / "cellsim.log"}, l.config);
  CellLinks links = sim.take_links();
  Staller staller(links.simulator_pid, stall);
  CellController cell(l.config, l.profile, l.kb, std::move(links), dir / "out");
  cell.set_observer(&staller);
  CampaignPlan plan;
  plan.name = "liveness";
  for (int i = 0; i < 2; ++i)
    plan.insertions.push_back(
        {"circular-chamfered", {0.4, -0.3, 0.0}, rac::nnc::LearningState::kOn, ""});
  Outcome out;
  {
    const auto participant = cell.join_lockstep();
    cell.start();
    EXPECT_TRUE(cell.supervisor("CALIBRATE").ok);
    EXPECT_EQ(set_param(cell, "end_depth_mm", 1.0), "");  // short insertions: ~30 moves
    out.report = run_plan(cell, plan);
  }
  staller.resume();  // in case the host gave up instead of waiting
  out.waited = staller.waited();
  cell.set_observer(nullptr);
  cell.stop();
  sim.stop();
  return out;
}

TEST(SimulatorLiveness, ASimulatorStoppedPastTheSupervisorTimeoutIsWaitedForAndChangesNothing) {
  const Outcome plain = two_insertions(Stall::kNone);
  const Outcome stalled = two_insertions(Stall::kStopAfterTheFirstInsertion);
  EXPECT_TRUE(stalled.waited) << "the host never said it waited for the stopped simulator";
  ASSERT_EQ(plain.report.insertions.size(), 2u);
  ASSERT_EQ(stalled.report.insertions.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const InsertionReport& a = plain.report.insertions[i];
    const InsertionReport& b = stalled.report.insertions[i];
    SCOPED_TRACE("insertion " + std::to_string(i + 1) + ": " + b.result + " " + b.comment);
    EXPECT_EQ(a.result, "ok") << a.comment;
    EXPECT_EQ(b.result, a.result);
    EXPECT_EQ(b.total_motions, a.total_motions);
    EXPECT_EQ(b.alignment_motions, a.alignment_motions);
    EXPECT_EQ(b.exploration_motions, a.exploration_motions);
    EXPECT_DOUBLE_EQ(b.max_force_lb, a.max_force_lb);
    EXPECT_DOUBLE_EQ(b.insertion_time_s, a.insertion_time_s);  // simulated time
  }
  EXPECT_EQ(stalled.report.alter.cycles, plain.report.alter.cycles);
  EXPECT_EQ(stalled.report.alter.repeated, plain.report.alter.repeated);
  EXPECT_EQ(stalled.report.alter.late, 0u);
}

TEST(SimulatorLiveness, ADeadSimulatorIsReportedAtOnceAsItsOwnErrorNamingItsProcess) {
  rac::test::TempDir dir;
  Loaded l;
  l.config.supervisor.timeout_s = 60;  // a report that waited for the timeout would say so
  CellsimLinks sim({l.config_dir, "circular-chamfered", 3, "sim", dir / "cellsim.log"}, l.config);
  CellLinks links = sim.take_links();
  const pid_t pid = links.simulator_pid;
  CellController cell(l.config, l.profile, l.kb, std::move(links), dir / "out");
  std::string error;
  {
    const auto participant = cell.join_lockstep();
    cell.start();
    EXPECT_TRUE(cell.supervisor("CALIBRATE").ok);
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    siginfo_t info{};
    ASSERT_EQ(::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT), 0);
    try {
      (void)cell.supervisor("STATUS");
    } catch (const rac::val::PeerGoneError& e) {
      error = e.what();
    }
  }
  cell.stop();
  sim.stop();
  EXPECT_NE(error.find("cellsim, pid " + std::to_string(pid) + ")"), std::string::npos) << error;
  EXPECT_NE(error.find("killed by signal 9"), std::string::npos) << error;
  EXPECT_NE(error.find("'STATUS'"), std::string::npos) << error;
  // Killed, it could not unlink its areas; the host did (a name left behind is handed to a later
  // cellsim when the pid comes round: "shm_open(...): File exists").
  const std::string mine = "-" + std::to_string(::getpid()) + "-";
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm")) {
    const std::string name = e.path().filename().string();
    EXPECT_FALSE(name.rfind("rac-", 0) == 0 && name.find(mine) != std::string::npos) << name;
  }
}

// The simulator killed in the middle of an insertion, while the host's threads sleep on its
// clock: they see its process gone (not a timer), the campaign ends with the error naming it
// and the report is returned (it used to hang for good, every thread asleep on a dead clock).
TEST(SimulatorLiveness, ASimulatorKilledMidInsertionEndsTheCampaignNamingItsProcess) {
  const Outcome out = two_insertions(Stall::kKillInTheFirstInsertion, 60);
  ASSERT_EQ(out.report.insertions.size(), 2u);
  const InsertionReport& first = out.report.insertions[0];
  EXPECT_EQ(first.result, "stopped") << first.comment;
  EXPECT_NE(first.comment.find("(cellsim, pid "), std::string::npos) << first.comment;
  EXPECT_NE(first.comment.find("killed by signal 9"), std::string::npos) << first.comment;
  EXPECT_EQ(first.comment.find("no prompt within"), std::string::npos) << first.comment;
  EXPECT_EQ(out.report.insertions[1].result, "stopped");
}

}  // namespace
