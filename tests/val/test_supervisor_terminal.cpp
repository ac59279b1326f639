// The supervisor terminal against the simulated VAL II monitor over a real pty pair.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "io/val/sim/val_simulator.hpp"
#include "io/val/supervisor_terminal.hpp"
#include "io/val/val_error.hpp"

namespace rac::val {
namespace {

class SupervisorTerminalTest : public ::testing::Test {
 protected:
  SupervisorTerminalTest() {
    ValSimConfig config;
    config.ack_timeout = 50 * rt::kNanosPerMilli;
    sim_ = std::make_unique<ValSimulator>(config, alter_pty_.take_master(),
                                          supervisor_pty_.take_master(), rt::real_clock(),
                                          TimingMode::kRealTime);
    terminal_.emplace(SerialLine::open({supervisor_pty_.slave_path(), kDefaultSupervisorBaud}),
                      rt::kNanosPerSecond);
    thread_ = std::thread([this] {
      while (!stop_.load()) sim_->service(5 * rt::kNanosPerMilli);
    });
  }
  ~SupervisorTerminalTest() override {
    stop_.store(true);
    thread_.join();
  }

  PtyPair alter_pty_;
  PtyPair supervisor_pty_;
  std::unique_ptr<ValSimulator> sim_;
  std::optional<SupervisorTerminal> terminal_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST_F(SupervisorTerminalTest, ExecutesACommandAndStripsTheEcho) {
  const SupervisorReply r = terminal_->execute("SPEED 3");
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.lines.empty()) << r.text();
  const SupervisorReply s = terminal_->execute("STATUS");
  ASSERT_TRUE(s.ok);
  ASSERT_GE(s.lines.size(), 2U);
  EXPECT_EQ(s.lines[1], "Speed 3, not calibrated");
}

TEST_F(SupervisorTerminalTest, ReturnsValErrorRepliesAsErrors) {
  const SupervisorReply r = terminal_->execute("FROB 1");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "*Unknown command* FROB");
  EXPECT_FALSE(terminal_->execute("SPEED 0").ok);
  EXPECT_EQ(terminal_->execute("EXECUTE ALTER").error, "*Robot not calibrated*");
  EXPECT_EQ(terminal_->execute("EXECUTE NOPE").error, "*Undefined program* NOPE");
  EXPECT_TRUE(terminal_->execute("FAULT drop@x").error.find("cycle is not a number") !=
              std::string::npos);
}

TEST_F(SupervisorTerminalTest, WhereReportsThePose) {
  const SupervisorReply r = terminal_->execute("where");
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.lines.size(), 2U);
  EXPECT_NE(r.lines[0].find("X[mm]"), std::string::npos);
}

TEST_F(SupervisorTerminalTest, AnAlterProgramWithoutAcknowledgementStopsWithAnError) {
  ASSERT_TRUE(terminal_->execute("CALIBRATE").ok);
  const SupervisorReply r =
      terminal_->execute("EXECUTE ALTER");  // nobody answers on the ALTER line
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "*ALTER not acknowledged*");
}

TEST_F(SupervisorTerminalTest, RefusesCommandsWithLineBreaks) {
  EXPECT_THROW((void)terminal_->execute("SPEED 3\rABORT"), SupervisorError);
}

TEST(SupervisorTerminal, TimesOutWhenNoPromptComes) {
  PtyPair pty;  // nobody on the other end
  SupervisorTerminal t(SerialLine::open({pty.slave_path(), 9600}));
  try {
    (void)t.execute("STATUS", 30 * rt::kNanosPerMilli);
    ADD_FAILURE() << "no timeout";
  } catch (const SupervisorError& e) {
    EXPECT_NE(std::string(e.what()).find("no prompt"), std::string::npos) << e.what();
  }
}

// The peer's process, not a timer, decides (issue #14): on the real clock a live peer's
// silence is still a timeout; on the simulated clock it is waited for until the reply comes.
TEST(SupervisorTerminal, OnTheRealClockALivePeersSilenceStillTimesOut) {
  PtyPair pty;  // nobody answers
  SupervisorTerminal t(SerialLine::open({pty.slave_path(), 9600}));
  int waits = 0;
  t.set_peer({::getpid(), "this test", false, [&waits](const std::string&) { ++waits; }});
  try {
    (void)t.execute("STATUS", 30 * rt::kNanosPerMilli);
    ADD_FAILURE() << "no timeout";
  } catch (const PeerGoneError& e) {
    ADD_FAILURE() << "a live peer called gone: " << e.what();
  } catch (const SupervisorError& e) {
    EXPECT_NE(std::string(e.what()).find("no prompt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(waits, 0);
}

TEST(SupervisorTerminal, OnTheSimClockALivePeerIsWaitedForPastTheTimeoutAndItsReplyRead) {
  PtyPair pty;
  SerialLine robot = pty.take_master();
  SupervisorTerminal t(SerialLine::open({pty.slave_path(), 9600}));
  std::string said;
  // The reply is written only once the terminal said it waits: it comes after the timeout.
  t.set_peer({::getpid(), "this test", true, [&](const std::string& line) {
                said = line;
                const std::string reply = "STATUS\r\nall well\r\n.";
                (void)robot.write_all(
                    {reinterpret_cast<const std::uint8_t*>(reply.data()), reply.size()},
                    rt::kNanosPerSecond);
              }});
  const SupervisorReply r = t.execute("STATUS", 30 * rt::kNanosPerMilli);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.text(), "all well");
  EXPECT_NE(said.find("no reply to 'STATUS'"), std::string::npos) << said;
  EXPECT_NE(said.find("this test is alive: waiting for it"), std::string::npos) << said;
}

TEST(SupervisorTerminal, ReportsABrokenLine) {
  auto pty = std::make_unique<PtyPair>();
  SupervisorTerminal t(SerialLine::open({pty->slave_path(), 9600}));
  pty.reset();  // the robot side hangs up
  EXPECT_THROW((void)t.execute("STATUS", 100 * rt::kNanosPerMilli), SupervisorError);
}

TEST(SerialLine, NamesTheDeviceWhenItCannotOpen) {
  try {
    (void)SerialLine::open({"/nonexistent/tty-rac", 38400});
    ADD_FAILURE() << "opened";
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/tty-rac"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rac::val
