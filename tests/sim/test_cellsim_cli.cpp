// The cellsim executable: `probe` output and errors, and `run` as a process with its ptys and
// shared memory (the contract rt/cell/campaign/cellsim_process.hpp relies on).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <variant>

#include "io/jr3/mapping.hpp"
#include "io/jr3/memory_map.hpp"
#include "io/val/alter_messages.hpp"
#include "io/val/frame_codec.hpp"
#include "io/val/serial_line.hpp"
#include "io/val/supervisor_terminal.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/shared_memory.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

struct Output {
  int status = -1;
  std::string text;
};

Output run(const std::string& args) {
  const std::string cmd = (rac::test::bin_dir() / "cellsim").string() + " " + args + " 2>&1";
  Output out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) out.text += buf;
  const int rc = ::pclose(p);
  out.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

std::map<std::string, std::string> key_values(const std::string& text) {
  std::map<std::string, std::string> kv;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return kv;
}

const std::string kConfig = " --config-dir " + (rac::test::source_dir() / "config").string();

TEST(CellsimProbe, PrintsBareKeyValueLinesForTheChamfer) {
  const auto out = run("probe --parts circular-chamfered --pose -1,0,-3.5,0,0,0" + kConfig);
  ASSERT_EQ(out.status, 0) << out.text;
  auto kv = key_values(out.text);
  for (const char* key : {"fx", "fy", "fz", "mx", "my", "mz", "state", "depth_mm", "ax", "ay", "az",
                          "arx", "ary", "arz"}) {
    ASSERT_TRUE(kv.count(key)) << key << "\n" << out.text;
  }
  EXPECT_EQ(kv["state"], "chamfer");
  EXPECT_GT(std::stod(kv["fx"]), 0.0);  // pushed toward the hole's centre
  EXPECT_GT(std::stod(kv["fz"]), 0.0);  // pressing down
  EXPECT_GT(std::stod(kv["my"]), 0.0);  // contact at -X pushing up: My = -x Fz > 0
}

TEST(CellsimProbe, FreeSpaceIsAllZero) {
  const auto out = run("probe --parts square-chamferless --pose 5,5,3,0,0,10" + kConfig);
  ASSERT_EQ(out.status, 0) << out.text;
  auto kv = key_values(out.text);
  EXPECT_EQ(kv["state"], "free");
  EXPECT_EQ(kv["fz"], "0.0000");
  EXPECT_EQ(kv["arz"], "10.0000");
}

TEST(CellsimProbe, AViaPathPressingTheTipIntoItsWallJams) {
  // Two-point contact at 1 deg (Whitney), then the tip pushed toward the wall its bottom edge
  // touches: friction there grows and the next push down cannot slide the peg. The support's
  // compliance centre at the tip, so the push moves the tip itself (with the calibrated cell's
  // centre 150 mm up the peg, the same wrist move leans the peg instead: io/sim/README.md).
  const auto out =
      run("probe --parts circular-chamferless --compliance-centre 0 --via 0,0,-9,0,1,0 --via "
          "-0.3,0,-9,0,1,0 --pose -0.3,0,-9.05,0,1,0" +
          kConfig);
  ASSERT_EQ(out.status, 0) << out.text;
  auto kv = key_values(out.text);
  EXPECT_EQ(kv["state"], "jammed");
  EXPECT_GT(std::stod(kv["fx"]), 0.0);  // the -X wall pushes back toward +X
}

TEST(CellsimProbe, BadInputIsNamed) {
  auto out = run("probe --parts circular-chamfered --pose 1,2,x,0,0,0" + kConfig);
  EXPECT_EQ(out.status, 2);
  EXPECT_NE(out.text.find("field z"), std::string::npos) << out.text;
  out = run("probe --parts circular-chamfered --pose 1,2,3" + kConfig);
  EXPECT_EQ(out.status, 2);
  EXPECT_NE(out.text.find("6 comma-separated"), std::string::npos) << out.text;
  out = run("probe --parts ../etc --pose 0,0,0,0,0,0" + kConfig);
  EXPECT_EQ(out.status, 2);
  EXPECT_NE(out.text.find("expected [a-z0-9-]+"), std::string::npos) << out.text;
  rac::test::TempDir dir;
  std::filesystem::create_directories(dir / "cell");
  std::FILE* f = std::fopen((dir / "cell" / "bad.toml").c_str(), "w");
  std::fputs("[peg]\nsection = \"hexagon\"\n", f);
  std::fclose(f);
  out = run("probe --parts bad --pose 0,0,0,0,0,0 --config-dir " + dir.path().string());
  EXPECT_EQ(out.status, 2);
  EXPECT_NE(out.text.find("bad.toml: peg.section: must be \"circular\", \"square\" or "
                          "\"radiused-square\", got \"hexagon\""),
            std::string::npos)
      << out.text;
}

// The simulator's files go through the product's strict reader (issue #14 item 7): a wrong type
// is refused naming the file, the dotted key, the type expected and the value found, never
// read as a default.
TEST(CellsimProbe, AWrongTypedKeyInASimulatorFileIsRefusedNamingFileKeyTypeAndValue) {
  rac::test::TempDir dir;
  std::filesystem::create_directories(dir / "cell");
  const auto write = [&dir](const std::string& name, const char* text) {
    std::FILE* f = std::fopen((dir / "cell" / name).c_str(), "w");
    std::fputs(text, f);
    std::fclose(f);
  };
  const std::string probe =
      "probe --parts odd --pose 0,0,0,0,0,0 --config-dir " + dir.path().string();
  write("odd.toml", "[peg]\nsize_mm = \"25\"\n");
  auto out = run(probe);
  EXPECT_EQ(out.status, 2);
  EXPECT_NE(out.text.find((dir / "cell" / "odd.toml").string() +
                          ": peg.size_mm: must be a number, got string \"25\""),
            std::string::npos)
      << out.text;
  write("odd.toml", "[peg]\nsection = \"circular\"\n");
  write("cell.toml", "[sensor]\nquantise = 1\n");
  out = run(probe);
  EXPECT_EQ(out.status, 2);
  EXPECT_NE(out.text.find((dir / "cell" / "cell.toml").string() +
                          ": sensor.quantise: must be true or false, got integer 1"),
            std::string::npos)
      << out.text;
}

// A running cellsim: started with pipes, announced links parsed, stopped by closing stdin.
class CellsimRun : public ::testing::Test {
 protected:
  void start(const std::string& extra) {
    int in_pipe[2], out_pipe[2];
    ASSERT_EQ(::pipe(in_pipe), 0);
    ASSERT_EQ(::pipe(out_pipe), 0);
    jr3_ = rac::rt::unique_shm_name("test-cellsim-jr3");
    const std::string cmd = (rac::test::bin_dir() / "cellsim").string() +
                            " run --calibrated --seed 4 --jr3-shm " + jr3_ + kConfig + extra;
    pid_ = ::fork();
    ASSERT_GE(pid_, 0);
    if (pid_ == 0) {
      ::dup2(in_pipe[0], 0);
      ::dup2(out_pipe[1], 1);
      ::close(in_pipe[1]);
      ::close(out_pipe[0]);
      ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), nullptr);
      ::_exit(127);
    }
    ::close(in_pipe[0]);
    ::close(out_pipe[1]);
    stdin_ = in_pipe[1];
    stdout_ = out_pipe[0];
    std::string buffer;
    for (int polls = 0; polls < 200 && buffer.find("ready\n") == std::string::npos; ++polls) {
      pollfd p{stdout_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char chunk[1024];
      const ssize_t n = ::read(stdout_, chunk, sizeof chunk);
      if (n <= 0) break;
      buffer.append(chunk, static_cast<std::size_t>(n));
    }
    ASSERT_NE(buffer.find("ready\n"), std::string::npos) << buffer;
    links_ = key_values(buffer);
  }
  void TearDown() override {
    if (stdin_ >= 0) ::close(stdin_);  // cellsim ends when its parent's pipe closes
    if (pid_ > 0) {
      int status = 0;
      for (int i = 0; i < 100 && ::waitpid(pid_, &status, WNOHANG) == 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      if (::waitpid(pid_, &status, WNOHANG) == 0) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        ADD_FAILURE() << "cellsim did not stop when its stdin closed";
      }
    }
    if (stdout_ >= 0) ::close(stdout_);
  }
  void alter_into_the_face(const std::string& clock);
  pid_t pid_ = -1;
  int stdin_ = -1, stdout_ = -1;
  std::string jr3_;
  std::map<std::string, std::string> links_;
};

TEST_F(CellsimRun, AnnouncesItsLinksServesTheSupervisorLineAndFeedsTheJr3) {
  start(" --clock real --parts circular-chamfered");
  ASSERT_EQ(links_["jr3"], jr3_);
  ASSERT_TRUE(links_.count("alter"));
  ASSERT_TRUE(links_.count("supervisor"));
  EXPECT_FALSE(links_.count("clock"));  // real time: no lock-step clock

  rac::val::SupervisorTerminal terminal(rac::val::SerialLine::open({links_["supervisor"], 9600}));
  auto r = terminal.execute("PLACE 30 0 0");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.lines.at(0), "Placed at 30.000 0.000 0.000");
  r = terminal.execute("PARTS nowhere");
  EXPECT_FALSE(r.ok);
  r = terminal.execute("TRUTH");
  ASSERT_TRUE(r.ok);
  EXPECT_NE(r.lines.at(0).find("state=free"), std::string::npos) << r.lines.at(0);
  r = terminal.execute("WHERE");  // VAL's own command, VAL's belief: the nominal start
  ASSERT_TRUE(r.ok);
  EXPECT_NE(r.lines.at(1).find("8.00"), std::string::npos) << r.lines.at(1);

  // The DSP runs: count1 advances and filter 0 reads the load's weight (not tared).
  auto area = rac::jr3::open_sim_area(jr3_);
  const auto c0 = area.area.load(rac::jr3::offset::count(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto c1 = area.area.load(rac::jr3::offset::count(1));
  EXPECT_NE(c0, c1);
  const double fz = area.area.load_signed(rac::jr3::offset::filter(0) + 2) * 50.0 / 16384.0;
  EXPECT_NEAR(fz, -1.2, 0.2);
}

TEST_F(CellsimRun, SensorFaultsOnTheSupervisorLineActOnTheSharedJr3) {
  start(" --clock real --parts circular-chamfered");
  rac::val::SupervisorTerminal terminal(rac::val::SerialLine::open({links_["supervisor"], 9600}));
  auto area = rac::jr3::open_sim_area(jr3_);
  const auto count_x = [&] { return area.area.load(rac::jr3::offset::kCountX); };
  const auto errors = [&] { return area.area.load(rac::jr3::offset::kErrors); };
  const auto fz = [&] {
    return area.area.load_signed(rac::jr3::offset::filter(0) + 2) * 50.0 / 16384.0;
  };

  auto r = terminal.execute("SENSOR FREEZE 400");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.lines.at(0), "Sensor frozen for 400.000 ms");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto frozen_at = count_x();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(count_x(), frozen_at);  // even the idle counter stopped: the host sees it stale
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_NE(count_x(), frozen_at);  // and it went on after 400 ms

  r = terminal.execute("SENSOR SATURATE fz 300");
  ASSERT_TRUE(r.ok) << r.error;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(errors(), rac::jr3::error::kSatFx << 2);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(errors(), 0);

  const double before = fz();
  ASSERT_TRUE(terminal.execute("SENSOR DRIFT 2").ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_NEAR(fz() - before, 2.0, 0.5);  // filter 0 carries the sensor's own noise

  r = terminal.execute("SENSOR SATURATE up");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("axis 'up' is not one of fx fy fz mx my mz"), std::string::npos)
      << r.error;
}

// A minimal ALTER host: acknowledges the handshake and answers every request with Z-. It runs
// SCHED_FIFO where the machine allows (as rac's ALTER thread does) and keeps its own worst
// request-to-reply time, so a late reply can be told the machine's (the host itself was
// descheduled) from the code's.
void answer_alter(rac::val::SerialLine& line, std::atomic<bool>& stop, std::atomic<int>& replies,
                  std::atomic<rac::rt::Nanos>& worst_turnaround) {
  (void)rac::rt::configure_current_thread({"test-alter", -1, 85, 0});
  rac::val::FrameDecoder decoder;
  std::uint8_t buf[256];
  std::uint8_t frame[rac::val::kMaxFramedMessage];
  while (!stop) {
    const auto r = line.read_some(buf, 20 * rac::rt::kNanosPerMilli);
    const rac::rt::Nanos t_read = rac::rt::real_clock().now();
    for (std::size_t i = 0; i < r.bytes; ++i) {
      if (decoder.feed(buf[i]) != rac::val::FrameDecoder::Event::kFrame) continue;
      const auto parsed = rac::val::parse_message(decoder.frame());
      if (!parsed.ok()) continue;
      std::optional<rac::val::Message> answer;
      if (const auto* start = std::get_if<rac::val::AlterStart>(&parsed.message)) {
        answer = rac::val::Ack{start->mode};
      } else if (const auto* req = std::get_if<rac::val::PathRequest>(&parsed.message)) {
        answer = rac::val::PathReply{req->seq, 0, rac::val::Increment{0, 0, -0.4, 0, 0, 0}};
        ++replies;
      }
      if (!answer) continue;
      const auto e = rac::val::encode_framed(*answer, frame);
      if (e.ok()) (void)line.write_all({frame, e.size}, 100 * rac::rt::kNanosPerMilli);
      const rac::rt::Nanos took = rac::rt::real_clock().now() - t_read;
      if (took > worst_turnaround) worst_turnaround = took;
    }
  }
}

void CellsimRun::alter_into_the_face(const std::string& clock) {
  start(" --parts square-chamfered --baud 0 " + clock);
  if (HasFatalFailure()) return;
  rac::val::SerialLine alter = rac::val::SerialLine::open({links_["alter"], 38400});
  std::atomic<bool> stop{false};
  std::atomic<int> replies{0};
  std::atomic<rac::rt::Nanos> worst{0};
  std::thread host([&] { answer_alter(alter, stop, replies, worst); });
  rac::val::SupervisorTerminal terminal(rac::val::SerialLine::open({links_["supervisor"], 9600}));
  ASSERT_TRUE(terminal.execute("PLACE 30 0 0").ok);
  auto area = rac::jr3::open_sim_area(jr3_);
  const auto fz_now = [&] {
    return area.area.load_signed(rac::jr3::offset::filter(3) + 2) * 50.0 / 16384.0;
  };
  const double fz_free = fz_now();
  // 25 cycles of Z- 0.4 mm: 10 mm down from 8 mm above the face, so ~2 mm into it (VAL's
  // belief) and a spring deflection of about that much in truth.
  auto r = terminal.execute("EXECUTE ALTER,25", 3 * rac::rt::kNanosPerSecond);
  ASSERT_TRUE(r.ok) << r.error;
  for (int i = 0; i < 100 && replies < 25; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // the transient settles
  // VAL's own lateness is not charged (simulator lag); a reply late because this host was
  // descheduled past the 28 ms period is the machine's doing: say so instead of failing.
  r = terminal.execute("STATUS");
  ASSERT_TRUE(r.ok) << r.error;
  const std::string status = r.lines.empty() ? "" : r.lines.back();
  const auto late_at = status.find(" late=");
  const long late = late_at == std::string::npos ? -1 : std::atol(status.c_str() + late_at + 6);
  if (late > 0 && worst.load() > 10 * rac::rt::kNanosPerMilli) {
    stop = true;
    host.join();
    GTEST_SKIP() << "the machine stalled this test's host: worst turnaround " << worst.load() / 1000
                 << " us, " << late << " late replies (" << status << ")";
  }
  EXPECT_EQ(late, 0) << status;
  EXPECT_EQ(replies, 25);
  r = terminal.execute("TRUTH");
  ASSERT_TRUE(r.ok);
  EXPECT_NE(r.lines.at(0).find("state=face"), std::string::npos) << r.lines.at(0);
  r = terminal.execute("WHERE");
  ASSERT_TRUE(r.ok);
  EXPECT_NE(r.lines.at(1).find("-2.00"), std::string::npos) << r.lines.at(1);
  EXPECT_GT(fz_now() - fz_free, 10.0);  // pressing down: fz > 0 (about 15 lb/mm x 2 mm)
  stop = true;
  host.join();
}

TEST_F(CellsimRun, AlterIncrementsMoveTheArmIntoContactAndTheSensorFeelsIt) {
  alter_into_the_face("--clock real");
}

TEST_F(CellsimRun, TheSameRunsLockStep) {
  alter_into_the_face("--clock sim --clock-shm " + rac::rt::unique_shm_name("test-cellsim-clock"));
}

TEST_F(CellsimRun, LockStepMastersASimulatedClock) {
  start(" --clock sim --parts square-chamfered --clock-shm " +
        rac::rt::unique_shm_name("test-cellsim-clock"));
  ASSERT_TRUE(links_.count("clock"));
  rac::val::SupervisorTerminal terminal(rac::val::SerialLine::open({links_["supervisor"], 9600}));
  auto r = terminal.execute("PLACE 0 0 1");
  ASSERT_TRUE(r.ok) << r.error;
  auto area = rac::jr3::open_sim_area(jr3_);
  const auto c0 = area.area.load(rac::jr3::offset::count(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_NE(area.area.load(rac::jr3::offset::count(1)), c0);
}

}  // namespace
