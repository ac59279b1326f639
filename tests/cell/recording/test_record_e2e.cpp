// `rac run --record DIR`, the console's `record start|stop|status` and `rac replay` end to end:
// the daemon (simulated cell, lock-step clock) as an operator runs it, over its real socket.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "io/console/client_connection.hpp"
#include "io/console/console_error.hpp"
#include "rt/core/process/child_process.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using rac::console::ClientConnection;
using namespace std::chrono_literals;

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A program of ours with stdout+stderr into `log`.
rac::rt::ChildProcess program(const std::string& name, std::vector<std::string> args,
                              const std::filesystem::path& log) {
  args.insert(args.begin(), (rac::test::bin_dir() / name).string());
  return rac::rt::ChildProcess(rac::rt::SpawnOptions{.argv = std::move(args),
                                                     .out = rac::rt::Stdio::to_file(log),
                                                     .err = rac::rt::Stdio::same_as_stdout()});
}

// The source config with the sampler at 8 kHz on the simulated clock (one cycle per DSP
// sample: what an exact replay needs).
std::filesystem::path config_at_8khz(const rac::test::TempDir& dir) {
  const auto to = dir / "config";
  std::filesystem::copy(rac::test::source_dir() / "config", to,
                        std::filesystem::copy_options::recursive);
  const std::string toml = read_text(to / "rac.toml");
  const std::string edited =
      std::regex_replace(toml, std::regex("sim_rate_hz = [0-9]+"), "sim_rate_hz = 8000");
  EXPECT_NE(edited, toml);
  std::ofstream(to / "rac.toml") << edited;
  return to;
}

std::vector<std::string> daemon_args(const rac::test::TempDir& dir,
                                     const std::filesystem::path& config,
                                     const std::filesystem::path& record) {
  return {"run",
          "--clock",
          "sim",
          "--socket",
          (dir / "console.sock").string(),
          "--config-dir",
          config.string(),
          "--out",
          (dir / "out").string(),
          "--record",
          record.string()};
}

std::optional<ClientConnection> connect_when_ready(const std::filesystem::path& socket,
                                                   rac::rt::ChildProcess& daemon) {
  for (int i = 0; i < 1200 && daemon.running(); ++i) {
    try {
      auto c = ClientConnection::connect_unix(socket);
      (void)c.read_line();  // the greeting: "RAC rac console protocol 1; ..."
      return c;
    } catch (const rac::console::ConsoleError&) {
      std::this_thread::sleep_for(50ms);
    }
  }
  return std::nullopt;
}

std::string ask(ClientConnection& c, const std::string& line) {
  EXPECT_TRUE(c.send_line(line));
  return c.read_reply().value_or("(closed)");
}

std::string field(const std::string& text, const std::string& key) {
  std::smatch m;
  if (std::regex_search(text, m, std::regex(key + "=(\\S+)"))) return m[1];
  return "";
}

std::uint64_t rows_in(const std::string& status) {
  const std::string rows = field(status, "rows");
  return rows.empty() ? 0 : std::stoull(rows);
}

TEST(RecordE2e, ADirectoryThatCannotBeWrittenStopsRacRunBeforeAnythingStarts) {
  rac::test::TempDir dir;
  std::ofstream(dir / "plain") << "not a directory";
  auto rac =
      program("rac", daemon_args(dir, rac::test::source_dir() / "config", dir / "plain" / "rec"),
              dir / "rac.log");
  EXPECT_EQ(rac.wait().code, 1);
  const std::string log = read_text(dir / "rac.log");
  EXPECT_NE(log.find("rac: recording directory " + (dir / "plain" / "rec").string()),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("console on"), std::string::npos) << log;
}

TEST(RecordE2e, RacRunRecordsFromItsFirstCycleTheConsoleStopsAndStartsAndRacReplayIsExact) {
  rac::test::TempDir dir;
  const auto config = config_at_8khz(dir);
  auto rac = program("rac", daemon_args(dir, config, dir / "rec"), dir / "rac.log");
  auto c = connect_when_ready(dir / "console.sock", rac);
  ASSERT_TRUE(c.has_value()) << read_text(dir / "rac.log");

  const std::string on = ask(*c, "record status");
  EXPECT_TRUE(on.starts_with("OK recording=on file=" + (dir / "rec").string())) << on;
  EXPECT_EQ(field(on, "rate_hz"), "8000") << on;
  EXPECT_TRUE(ask(*c, "record start").starts_with("ERR failed already recording")) << "twice";

  EXPECT_TRUE(ask(*c, "set end_depth_mm 1").starts_with("OK"));
  EXPECT_TRUE(ask(*c, "place 0.4 -0.3 0").starts_with("OK"));
  EXPECT_TRUE(ask(*c, "insert").starts_with("OK"));
  std::string result;
  for (int i = 0; i < 1200 && !result.starts_with("OK insert "); ++i) {
    std::this_thread::sleep_for(100ms);
    result = ask(*c, "result");
  }
  EXPECT_NE(result.find("insert done"), std::string::npos) << result;

  const std::string stopped = ask(*c, "record stop");
  EXPECT_NE(stopped.find(" 0 dropped (seq 0.."), std::string::npos) << stopped;
  const std::string file = stopped.substr(3, stopped.find(": ") - 3);
  EXPECT_TRUE(std::filesystem::is_regular_file(file)) << stopped;
  const std::string off = ask(*c, "record status");
  EXPECT_TRUE(off.starts_with("OK recording=off last=" + file)) << off;
  EXPECT_TRUE(ask(*c, "record stop").starts_with("ERR failed not recording"));
  std::ofstream(dir / "plain") << "not a directory";
  const std::string refused = ask(*c, "record start " + (dir / "plain" / "rec").string());
  EXPECT_TRUE(
      refused.starts_with("ERR failed recording directory " + (dir / "plain" / "rec").string()))
      << refused;

  // A second recording, relative to the daemon's --out, left on at the daemon's stop: it is
  // finished (renamed, with its trailer) on the way out and named in the log.
  const std::string second = ask(*c, "record start later");
  EXPECT_TRUE(second.starts_with("OK recording to " + (dir / "out" / "later").string())) << second;
  // Stopped before the drain thread wrote a row, it would be an empty recording (which replay
  // refuses as such): wait for its first rows, as the daemon counts them.
  std::string status = ask(*c, "record status");
  for (int i = 0; i < 1000 && rows_in(status) == 0; ++i) {
    std::this_thread::sleep_for(10ms);
    status = ask(*c, "record status");
  }
  EXPECT_GT(rows_in(status), 0u) << status;
  (void)rac.signal(SIGTERM);
  EXPECT_EQ(rac.wait().code, 0);
  const std::string log = read_text(dir / "rac.log");
  EXPECT_NE(log.find("rac: recorded " + (dir / "out" / "later").string()), std::string::npos)
      << log;

  // The first recording (from the sampler's first cycle) replays bit for bit.
  auto replay = program("rac", {"replay", file}, dir / "replay.log");
  EXPECT_EQ(replay.wait().code, 0) << read_text(dir / "replay.log");
  const std::string printed = read_text(dir / "replay.log");
  std::cout << printed;
  EXPECT_NE(printed.find("replay: EXACT"), std::string::npos) << printed;

  // A recording that did not start at the first cycle says why it cannot be exact.
  std::filesystem::path later;
  for (const auto& e : std::filesystem::directory_iterator(dir / "out" / "later")) later = e.path();
  auto partial = program("rac", {"replay", later.string()}, dir / "partial.log");
  EXPECT_EQ(partial.wait().code, 1);
  EXPECT_NE(read_text(dir / "partial.log").find("not exact by construction: the recording starts"),
            std::string::npos)
      << read_text(dir / "partial.log");
}

// What a crash leaves: the hidden .part file, every row written so far and no trailer; it
// still reads (and, recorded from the first cycle at 8 kHz, still replays bit for bit).
TEST(RecordE2e, AKilledDaemonLeavesAPartFileWhoseRowsStillReplay) {
  rac::test::TempDir dir;
  const auto config = config_at_8khz(dir);
  auto rac = program("rac", daemon_args(dir, config, dir / "rec"), dir / "rac.log");
  auto c = connect_when_ready(dir / "console.sock", rac);
  ASSERT_TRUE(c.has_value()) << read_text(dir / "rac.log");
  EXPECT_TRUE(ask(*c, "bias").starts_with("OK"));  // something happens: a tare
  std::string status;
  for (int i = 0; i < 600; ++i) {
    status = ask(*c, "record status");
    if (rows_in(status) > 20000) break;
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_GT(rows_in(status), 20000u) << status;
  c.reset();
  (void)rac.signal(SIGKILL);  // as a crash or the OOM killer would
  (void)rac.wait();
  std::filesystem::path part;
  int finished = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "rec")) {
    if (e.path().extension() == ".part") part = e.path();
    if (e.path().extension() == ".csv") ++finished;
  }
  EXPECT_EQ(finished, 0) << "a killed recording must not look finished";
  ASSERT_FALSE(part.empty()) << "no .part file in " << (dir / "rec");
  // A kill in the middle of a write() may tear the last row; the documented recovery is to
  // drop that line (recording_file.hpp). Whole rows are never torn.
  const std::string text = read_text(part);
  ASSERT_FALSE(text.empty());
  if (text.back() != '\n') {
    std::filesystem::resize_file(part, text.rfind('\n') + 1);
    std::cout << "the kill tore the last row; dropped it\n";
  }
  auto replay = program("rac", {"replay", part.string()}, dir / "replay.log");
  EXPECT_EQ(replay.wait().code, 0) << read_text(dir / "replay.log");
  EXPECT_NE(read_text(dir / "replay.log").find("replay: EXACT"), std::string::npos)
      << read_text(dir / "replay.log");
}

TEST(RecordE2e, RacReplayRefusesAFileThatIsNotARecordingNamingWhy) {
  rac::test::TempDir dir;
  std::ofstream(dir / "old.csv") << "t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n";
  auto replay = program("rac", {"replay", (dir / "old.csv").string()}, dir / "replay.log");
  EXPECT_EQ(replay.wait().code, 2);
  EXPECT_NE(read_text(dir / "replay.log").find("metadata line"), std::string::npos)
      << read_text(dir / "replay.log");
}

}  // namespace
