// The NNC worker inside the controller, on the simulated cell in-process: CellController::
// insert() runs the insertion on the rac-nnc thread (seen from the insertion's own step hook),
// for a lock-step participant (a campaign) and for a thread that is none (the console's job),
// and the operator's e-stop from another thread ends an insertion the worker is running while
// its requester waits.
#include <gtest/gtest.h>
#include <pthread.h>

#include <atomic>
#include <mutex>
#include <semaphore>
#include <string>
#include <thread>
#include <vector>

#include "nnc/kb_file.hpp"
#include "rt/cell/campaign/cellsim_links.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using namespace rac::cell;

// Where the insertion's steps ran, and a signal at a chosen step.
class StepWatch final : public CellObserver {
 public:
  void on_sample(const WrenchSample&) noexcept override {}
  void on_event(const std::string&) override {}
  void on_step(const StepView& step) override {
    char name[16] = {};
    pthread_getname_np(pthread_self(), name, sizeof name);
    std::lock_guard lock(mutex_);
    names_.emplace_back(name);
    ids_.push_back(std::this_thread::get_id());
    if (step.trace.step == signal_at_) reached_.release();
  }
  void on_insertion(const InsertionReport&) override {}

  void signal_at(int step) { signal_at_ = step; }
  std::counting_semaphore<>& reached() { return reached_; }
  std::vector<std::string> names() const {
    std::lock_guard lock(mutex_);
    return names_;
  }
  std::vector<std::thread::id> ids() const {
    std::lock_guard lock(mutex_);
    return ids_;
  }
  void clear() {
    std::lock_guard lock(mutex_);
    names_.clear();
    ids_.clear();
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> names_;
  std::vector<std::thread::id> ids_;
  std::atomic<int> signal_at_{-1};
  std::counting_semaphore<> reached_{0};
};

struct Cell {
  rac::test::TempDir dir;
  std::filesystem::path config_dir = rac::test::source_dir() / "config";
  RacConfig config = load_rac_config(config_dir / "rac.toml");
  CellProfile profile = load_profile(profile_path(config_dir, config.nnc.profile));
  rac::nnc::KnowledgeBase kb =
      rac::nnc::load_knowledge_base(config_dir / config.nnc.kb, profile.learning.kb_capacity);
  CellsimLinks sim{{config_dir, "circular-chamfered", 3, "sim", dir / "cellsim.log"}, config};
};

const InsertionPlan kPlan{"circular-chamfered", {0.4, -0.3, 0.0}, rac::nnc::LearningState::kOn, ""};

void expect_on_the_worker(const StepWatch& watch, std::thread::id requester) {
  const auto names = watch.names();
  const auto ids = watch.ids();
  ASSERT_FALSE(names.empty()) << "the insertion made no step";
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(names[i], "rac-nnc") << "step " << i + 1;
    EXPECT_NE(ids[i], requester) << "step " << i + 1 << " ran on the requester";
  }
}

TEST(NncWorkerInTheCell, InsertRunsTheInsertionOnTheWorkerForAParticipantAndForAJobThread) {
  Cell c;
  StepWatch watch;
  CellController cell(c.config, c.profile, c.kb, c.sim.take_links(), c.dir / "out");
  cell.set_observer(&watch);
  {
    const auto participant = cell.join_lockstep();  // a campaign's thread
    cell.start();
    ASSERT_TRUE(cell.supervisor("CALIBRATE").ok);
    const InsertionReport r = cell.insert(kPlan, 1);
    EXPECT_EQ(r.result, "ok") << r.comment;
    EXPECT_EQ(static_cast<std::size_t>(r.total_motions), watch.names().size());
    expect_on_the_worker(watch, std::this_thread::get_id());
    (void)cell.reset();
  }
  watch.clear();
  std::thread job([&] {  // the console's job thread: no participant of its own
    (void)cell.supervisor("HOME");
    const InsertionReport r = cell.insert(kPlan, 2);
    EXPECT_FALSE(r.steps.empty()) << r.result << ": " << r.comment;
    expect_on_the_worker(watch, std::this_thread::get_id());
  });
  job.join();
  cell.set_observer(nullptr);
  cell.stop();
  c.sim.stop();
}

TEST(NncWorkerInTheCell, TheOperatorsEStopEndsAnInsertionTheWorkerRuns) {
  Cell c;
  StepWatch watch;
  watch.signal_at(3);
  CellController cell(c.config, c.profile, c.kb, c.sim.take_links(), c.dir / "out");
  cell.set_observer(&watch);
  InsertionReport r;
  {
    const auto participant = cell.join_lockstep();
    cell.start();
    ASSERT_TRUE(cell.supervisor("CALIBRATE").ok);
    // The console's server thread: trips the e-stop while the requester waits on the worker.
    std::thread console([&] {
      watch.reached().acquire();
      cell.safety().trip(SafetyCause::kEmergencyStop, cell.clock().now());
    });
    r = cell.insert(kPlan, 1);
    watch.reached().release();  // an insertion that ended before step 3 leaves none waiting
    console.join();
  }
  cell.set_observer(nullptr);
  cell.stop();
  c.sim.stop();
  EXPECT_EQ(r.result, "stopped") << r.comment;
  EXPECT_GE(r.steps.size(), 3u);
  EXPECT_LT(r.steps.size(), 20u) << "the e-stop did not end the insertion";
}

}  // namespace
