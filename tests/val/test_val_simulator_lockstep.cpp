// ValSimulator driven lock-step on a SimClock (as the simulated cell embeds it), answered by
// the real ALTER scheduler over a pty pair, with the arm plugged in from outside.
#include <gtest/gtest.h>

#include "io/val/sim/val_simulator.hpp"
#include "rt/cell/alter/alter_scheduler.hpp"
#include "rt/core/shared_memory.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::val {
namespace {

class CountingArm final : public ArmModel {
 public:
  void begin_alter(AlterMode) override { ++sessions; }
  void apply(const Increment& v, AlterMode) override {
    ++applied;
    pose_.x += v.dx;
  }
  [[nodiscard]] Pose pose() const override { return pose_; }
  int sessions = 0;
  int applied = 0;

 private:
  Pose pose_;
};

TEST(ValSimulatorLockStep, RunsOneCyclePerCallOnSimulatedTimeWithAPluggedInArm) {
  rt::SimClock clock = rt::SimClock::create(rt::unique_shm_name("valsim-lockstep"));
  PtyPair alter_pty, supervisor_pty;
  SerialLine host = SerialLine::open({alter_pty.slave_path(), kDefaultAlterBaud});
  ValSimulator sim({}, alter_pty.take_master(), supervisor_pty.take_master(), clock,
                   TimingMode::kLockStep);
  CountingArm arm;
  sim.set_arm(&arm);
  sim.set_command_hook(
      [](std::string_view verb, std::string_view) -> std::optional<std::vector<std::string>> {
        if (verb == "PARTS") return std::vector<std::string>{"2 parts"};
        return std::nullopt;
      });
  EXPECT_EQ(sim.execute("PARTS").at(0), "2 parts");

  rt::SpscChannel<cell::MotionCommand> commands(16);
  rt::SpscChannel<cell::MotionCompletion> completions(16);
  rt::Mailbox<cell::LinkStatus> status;
  cell::AlterScheduler sched({}, host, rt::real_clock(), commands, completions, status, nullptr);
  (void)sched.start({"rac-alter", -1, 0, 64 * 1024});
  for (std::uint64_t k = 1; k <= 4; ++k) ASSERT_TRUE(commands.try_push({k, {0.1, 0, 0, 0, 0, 0}}));

  (void)sim.execute("CALIBRATE");
  ASSERT_EQ(sim.execute("EXECUTE ALTER, 5").at(0).rfind("ALTER started", 0), 0U);
  for (int cycle = 1; cycle <= 5; ++cycle) {
    const CycleResult r = sim.run_cycle();
    EXPECT_EQ(r, cycle < 5 ? CycleResult::kApplied : CycleResult::kEnded) << cycle;
    clock.advance_to(clock.now() + kDefaultPeriod);  // the cell, as clock master
  }
  sched.stop();
  EXPECT_EQ(arm.sessions, 1);
  EXPECT_EQ(arm.applied, 5);
  EXPECT_NEAR(arm.pose().x, 0.4, 1e-9);
  EXPECT_EQ(sim.stats().late, 0U);
  EXPECT_EQ(clock.now(), 5 * kDefaultPeriod);
  EXPECT_EQ(sim.history().size(), 5U);
}

}  // namespace
}  // namespace rac::val
