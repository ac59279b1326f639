// The cellsim executable: `probe` output and errors, and `run` as a process with its ptys and
// shared memory (the contract rt/cell/campaign/cellsim_process.hpp relies on).
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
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
#include "rt/core/process/child_process.hpp"
#include "rt/core/process/line_reader.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/shared_memory.hpp"
#include "rt/core/sim_clock.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

struct Output {
  int status = -1;
  std::string text;
};

using namespace std::chrono_literals;

// `cellsim <words of args>` (no word holds a space: the paths are ours).
std::vector<std::string> cellsim_argv(const std::string& args) {
  std::vector<std::string> argv{(rac::test::bin_dir() / "cellsim").string()};
  std::istringstream words(args);
  for (std::string w; words >> w;) argv.push_back(w);
  return argv;
}

Output run(const std::string& args) {
  rac::rt::SpawnOptions o{.argv = cellsim_argv(args), .err = rac::rt::Stdio::same_as_stdout()};
  const auto r = rac::rt::run_to_end(o, "", 120s);
  return Output{r.status.code, r.out};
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
  // The twist stiffness is pinned too (BRIEF's 30 lb·in/deg): at the calibrated cell's 45 the
  // stiffer support holds the tilt against the wall and the probe ends wedged, not jammed.
  const auto out =
      run("probe --parts circular-chamferless --compliance-centre 0 --angular-stiffness 30 "
          "--via 0,0,-9,0,1,0 --via "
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

// The DSP's sample counter (count_x: +1 per 8 kHz sample, even with no data processed).
std::uint16_t samples(const rac::jr3::MappedArea& area) {
  return area.area.load(rac::jr3::offset::kCountX);
}

// Waits until the DSP has run `n` more samples (sensor time, whichever clock drives it).
// The shared memory sends no event: it is read every millisecond, up to 60 s of real time.
[[nodiscard]] bool wait_for_samples(const rac::jr3::MappedArea& area, std::uint32_t n) {
  std::uint16_t last = samples(area);
  std::uint32_t seen = 0;
  for (const auto until = std::chrono::steady_clock::now() + 60s;
       seen < n && std::chrono::steady_clock::now() < until;) {
    std::this_thread::sleep_for(1ms);
    const std::uint16_t now = samples(area);
    seen += static_cast<std::uint16_t>(now - last);
    last = now;
  }
  return seen >= n;
}

// A running cellsim: started with pipes, announced links parsed, stopped by closing stdin.
class CellsimRun : public ::testing::Test {
 protected:
  void start(const std::string& extra) {
    jr3_ = rac::rt::unique_shm_name("test-cellsim-jr3");
    child_.emplace(rac::rt::SpawnOptions{
        .argv = cellsim_argv("run --calibrated --seed 4 --jr3-shm " + jr3_ + kConfig + extra),
        .in = rac::rt::Stdio::pipe(),
        .out = rac::rt::Stdio::pipe()});
    rac::rt::LineReader out(child_->stdout_pipe().get());
    std::string announced;
    for (auto line = out.next(60s); line && *line != "ready"; line = out.next(60s)) {
      announced += *line + "\n";
    }
    ASSERT_FALSE(out.ended()) << "cellsim ended before ready:\n" << announced;
    links_ = key_values(announced);
    ASSERT_TRUE(links_.count("jr3")) << "cellsim was not ready in 60 s:\n" << announced;
  }
  void TearDown() override {
    registration_.reset();  // the master waits for no participant of ours any more
    clock_.reset();
    if (!child_) return;
    child_->stdin_pipe().reset();  // cellsim ends when its parent's pipe closes
    if (!child_->wait_for(20s)) {
      (void)child_->stop(0s);
      ADD_FAILURE() << "cellsim did not stop in 20 s when its stdin closed";
    }
  }
  // The lock-step clock cellsim masters, with this thread registered on it: simulated time
  // stands still while the test talks to the supervisor line and moves only while it sleeps.
  // The first sleep hands the clock over (the master may be mid-sample when we register).
  void join_clock() {
    clock_.emplace(rac::rt::SimClock::open(links_.at("clock")));
    registration_.emplace(clock_->register_thread());
    ASSERT_TRUE(clock_->sleep_until(clock_->now() + rac::rt::kNanosPerMilli));
  }
  [[nodiscard]] bool sleep_ms(rac::rt::Nanos from, double ms) {
    return clock_->sleep_until(from + static_cast<rac::rt::Nanos>(ms * 1e6));
  }
  void alter_into_the_face(const std::string& clock);
  std::optional<rac::rt::ChildProcess> child_;
  std::optional<rac::rt::SimClock> clock_;
  std::optional<rac::rt::SimClock::Registration> registration_;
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

  // The DSP runs: samples are counted, count1 advances, and filter 0 reads the load's weight
  // (not tared).
  auto area = rac::jr3::open_sim_area(jr3_);
  const auto c0 = area.area.load(rac::jr3::offset::count(1));
  ASSERT_TRUE(wait_for_samples(area, 80)) << "no 10 ms of DSP samples in 60 s";
  EXPECT_NE(area.area.load(rac::jr3::offset::count(1)), c0);
  const double fz = area.area.load_signed(rac::jr3::offset::filter(0) + 2) * 50.0 / 16384.0;
  EXPECT_NEAR(fz, -1.2, 0.2);
}

// On the lock-step clock, with the test a participant: every fault's start and end is
// checked at its own simulated instant, whatever the machine's load.
TEST_F(CellsimRun, SensorFaultsOnTheSupervisorLineActOnTheSharedJr3) {
  start(" --clock sim --parts circular-chamfered --clock-shm " +
        rac::rt::unique_shm_name("test-cellsim-clock"));
  ASSERT_NO_FATAL_FAILURE(join_clock());
  rac::val::SupervisorTerminal terminal(rac::val::SerialLine::open({links_["supervisor"], 9600}));
  auto area = rac::jr3::open_sim_area(jr3_);
  const auto errors = [&] { return area.area.load(rac::jr3::offset::kErrors); };
  const auto fz = [&] {
    return area.area.load_signed(rac::jr3::offset::filter(0) + 2) * 50.0 / 16384.0;
  };

  // The request is applied before the next sample after the reply: 3200 samples frozen.
  rac::rt::Nanos t = clock_->now();
  const std::uint16_t before_freeze = samples(area);
  auto r = terminal.execute("SENSOR FREEZE 400");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.lines.at(0), "Sensor frozen for 400.000 ms");
  ASSERT_TRUE(sleep_ms(t, 100));
  EXPECT_LE(static_cast<std::uint16_t>(samples(area) - before_freeze),
            1);  // the host sees it stale
  ASSERT_TRUE(sleep_ms(t, 399));
  EXPECT_LE(static_cast<std::uint16_t>(samples(area) - before_freeze), 1) << "thawed early";
  ASSERT_TRUE(sleep_ms(t, 500));  // it went on after 400 ms: 100 ms of samples since
  EXPECT_NEAR(static_cast<std::uint16_t>(samples(area) - before_freeze), 800, 2);

  t = clock_->now();
  r = terminal.execute("SENSOR SATURATE fz 300");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_TRUE(sleep_ms(t, 1));
  EXPECT_EQ(errors(), rac::jr3::error::kSatFx << 2);
  ASSERT_TRUE(sleep_ms(t, 299));
  EXPECT_EQ(errors(), rac::jr3::error::kSatFx << 2) << "cleared early";
  ASSERT_TRUE(sleep_ms(t, 301));
  EXPECT_EQ(errors(), 0);

  t = clock_->now();
  const double before = fz();
  ASSERT_TRUE(terminal.execute("SENSOR DRIFT 2").ok);
  ASSERT_TRUE(sleep_ms(t, 50));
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
// The host's replies, counted where the test can wait for a number of them.
class ReplyCount {
 public:
  void add() {
    {
      const std::lock_guard lock(mutex_);
      ++count_;
    }
    changed_.notify_all();
  }
  [[nodiscard]] bool wait_for(int n, std::chrono::seconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return count_ >= n; });
  }
  [[nodiscard]] int get() {
    const std::lock_guard lock(mutex_);
    return count_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int count_ = 0;
};

void answer_alter(rac::val::SerialLine& line, std::atomic<bool>& stop, ReplyCount& replies,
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
      }
      if (!answer) continue;
      const auto e = rac::val::encode_framed(*answer, frame);
      if (e.ok()) (void)line.write_all({frame, e.size}, 100 * rac::rt::kNanosPerMilli);
      if (std::holds_alternative<rac::val::PathReply>(*answer)) replies.add();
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
  ReplyCount replies;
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
  const bool all_replied = replies.wait_for(25, 60s);
  ASSERT_TRUE(wait_for_samples(area, 4800))
      << "no 600 ms of DSP samples in 60 s";  // the transient settles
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
  EXPECT_TRUE(all_replied);
  EXPECT_EQ(replies.get(), 25);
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

// The master moves the clock only when its participants sleep, exactly to the instant they
// asked for, with the DSP's samples in between: 100 ms is 800 samples, and a supervisor
// exchange takes no simulated time at all.
TEST_F(CellsimRun, LockStepMastersASimulatedClock) {
  start(" --clock sim --parts square-chamfered --clock-shm " +
        rac::rt::unique_shm_name("test-cellsim-clock"));
  ASSERT_TRUE(links_.count("clock"));
  ASSERT_NO_FATAL_FAILURE(join_clock());
  rac::val::SupervisorTerminal terminal(rac::val::SerialLine::open({links_["supervisor"], 9600}));
  auto area = rac::jr3::open_sim_area(jr3_);
  const rac::rt::Nanos t0 = clock_->now();
  const std::uint16_t s0 = samples(area);
  auto r = terminal.execute("PLACE 0 0 1");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_TRUE(terminal.execute("TRUTH").ok);
  EXPECT_EQ(clock_->now(), t0) << "the exchanges took simulated time";
  EXPECT_EQ(samples(area), s0) << "the DSP ran while the participant was awake";
  ASSERT_TRUE(sleep_ms(t0, 100));
  EXPECT_EQ(clock_->now(), t0 + 100 * rac::rt::kNanosPerMilli);
  EXPECT_EQ(static_cast<std::uint16_t>(samples(area) - s0), 800);
}

}  // namespace
