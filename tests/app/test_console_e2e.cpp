// The operator console end to end: each test starts the real `rac run` daemon (simulated cell,
// lock-step clock) on a socket in its own temporary directory and does what an operator does,
// through real `rac-console` pipe invocations, or through the socket directly where one
// session needs several lines in a row (subscriptions, raw bytes, two clients at once).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "io/console/client_connection.hpp"
#include "io/console/console_error.hpp"
#include "nnc/kb_file.hpp"
#include "tests/support/temp_dir.hpp"

extern char** environ;

namespace {

using rac::console::ClientConnection;
using namespace std::chrono_literals;

const std::set<std::string> kResults{"ok",          "force_limit",  "oscillation", "timeout",
                                     "alter_abort", "sensor_fault", "stopped"};

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The `rac run` daemon as a child process; stopped with SIGTERM (as systemd would).
class Daemon {
 public:
  explicit Daemon(const rac::test::TempDir& dir)
      : socket_(dir / "console.sock"), log_(dir / "daemon.log") {
    const std::vector<std::string> args{(rac::test::bin_dir() / "rac").string(),
                                        "run",
                                        "--clock",
                                        "sim",
                                        "--socket",
                                        socket_.string(),
                                        "--config-dir",
                                        (rac::test::source_dir() / "config").string(),
                                        "--out",
                                        (dir / "out").string()};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) pid_ = -1;
  }
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  ~Daemon() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 200 && !exited(); ++i) std::this_thread::sleep_for(50ms);
    if (!exited()) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  /// Waits until the console accepts connections; false (and the log) when it never does.
  [[nodiscard]] bool wait_ready(std::chrono::seconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (pid_ > 0 && !exited() && std::chrono::steady_clock::now() < until) {
      try {
        (void)ClientConnection::connect_unix(socket_);
        return true;
      } catch (const rac::console::ConsoleError&) {
        std::this_thread::sleep_for(50ms);
      }
    }
    return false;
  }

  [[nodiscard]] const std::filesystem::path& socket() const { return socket_; }
  [[nodiscard]] std::string log() const { return read_text(log_); }

 private:
  bool exited() {
    if (reaped_) return true;
    reaped_ = ::waitpid(pid_, nullptr, WNOHANG) == pid_;
    return reaped_;
  }

  std::filesystem::path socket_;
  std::filesystem::path log_;
  pid_t pid_ = -1;
  bool reaped_ = false;
};

struct ConsoleRun {
  int exit_code = -1;
  std::vector<std::string> lines;  // stdout and stderr, in order
  [[nodiscard]] std::string text() const {
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
  }
};

class ConsoleEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    daemon_ = std::make_unique<Daemon>(dir_);
    ASSERT_TRUE(daemon_->wait_ready(60s)) << daemon_->log();
  }

  /// One `rac-console` pipe invocation: `input` on its stdin, one command per line.
  ConsoleRun console(const std::string& input, const std::string& options = "") {
    const auto in = dir_ / ("in-" + std::to_string(++runs_) + ".txt");
    std::ofstream(in) << input;
    const std::string cmd = (rac::test::bin_dir() / "rac-console").string() + " --socket " +
                            daemon_->socket().string() + " " + options + " < " + in.string() +
                            " 2>&1";
    ConsoleRun r;
    FILE* p = ::popen(cmd.c_str(), "r");
    char buf[8192];
    while (p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr) {
      std::string line(buf);
      if (!line.empty() && line.back() == '\n') line.pop_back();
      r.lines.push_back(line);
    }
    const int status = p != nullptr ? ::pclose(p) : -1;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
  }

  /// The reply to one command sent through rac-console.
  std::string reply(const std::string& command) {
    const auto r = console(command + "\n");
    return r.lines.empty() ? "(no reply, exit " + std::to_string(r.exit_code) + ")"
                           : r.lines.back();
  }

  std::string status() { return reply("status"); }
  // The status without the thread placement fields: which CPU an unpinned thread ran on last is
  // the kernel's business from one moment to the next, not the cell's state.
  std::string cell_status() {
    std::string s = status();
    for (const std::string key : {" threads=", " simulator_threads="}) {
      const auto at = s.find(key);
      if (at == std::string::npos) continue;
      const auto end = s.find(' ', at + 1);
      s.erase(at, end == std::string::npos ? std::string::npos : end - at);
    }
    return s;
  }

  /// Polls `status` until no job runs; the last status line.
  std::string wait_idle(std::chrono::seconds timeout = 120s) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    std::string s = status();
    while (s.find(" job=none") == std::string::npos && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(100ms);
      s = status();
    }
    return s;
  }

  ClientConnection connect() {
    auto c = ClientConnection::connect_unix(daemon_->socket());
    const auto banner = c.read_line();
    EXPECT_TRUE(banner && banner->starts_with("RAC ")) << banner.value_or("(closed)");
    return c;
  }

  static std::string ask(ClientConnection& c, const std::string& line) {
    EXPECT_TRUE(c.send_line(line));
    return c.read_reply().value_or("(closed)");
  }

  /// The next EVENT line of `topic` on a subscribed connection.
  static std::string next_event(ClientConnection& c, const std::string& topic) {
    for (;;) {
      const auto line = c.read_line();
      if (!line) return "(closed)";
      if (line->starts_with("EVENT " + topic + " ")) return *line;
    }
  }

  rac::test::TempDir dir_;
  std::unique_ptr<Daemon> daemon_;
  int runs_ = 0;
};

/// The value of `key=` in a status line ("" when absent).
std::string field(const std::string& status, const std::string& key) {
  const auto at = status.find(" " + key + "=");
  if (at == std::string::npos) return "";
  const auto from = at + key.size() + 2;
  return status.substr(from, status.find(' ', from) - from);
}

int number_after(const std::string& text, const std::string& key) {
  const auto f = field(" " + text, key);
  return f.empty() ? -1 : std::stoi(f);
}

TEST_F(ConsoleEndToEnd, GreetsListsEveryCommandAndReportsStatus) {
  auto c = ClientConnection::connect_unix(daemon_->socket());
  const auto banner = c.read_line();
  ASSERT_TRUE(banner);
  EXPECT_TRUE(banner->starts_with("RAC rac console protocol 1")) << *banner;

  const std::string help = ask(c, "help");
  ASSERT_TRUE(help.starts_with("OK ")) << help;
  for (const char* command : {"status ",     "result ",         "bias ",
                              "learn state", "kb load file",    "kb save file [--force]",
                              "kb show ",    "teach motion",    "place dx dy drz",
                              "parts name",  "insert ",         "campaign file [insertions]",
                              "stop ",       "estop ",          "reset ",
                              "get param",   "set param value", "latency ",
                              "faults ",     "inject spec",     "quit "}) {
    EXPECT_NE(help.find(command), std::string::npos) << command << " missing from: " << help;
  }
  EXPECT_NE(ask(c, "help campaign").find("first N insertions"), std::string::npos);

  const auto s = console("status\n");
  EXPECT_EQ(s.exit_code, 0) << s.text();
  ASSERT_EQ(s.lines.size(), 1u) << s.text();
  EXPECT_TRUE(s.lines[0].starts_with("OK clock=sim profile=original ")) << s.lines[0];
  EXPECT_EQ(field(s.lines[0], "safety"), "none");
  EXPECT_EQ(field(s.lines[0], "job"), "none");
  EXPECT_GT(std::stoi(field(s.lines[0], "kb")), 0);
}

TEST_F(ConsoleEndToEnd, PlacesThePegAndRunsOneInsertionAsAJob) {
  const auto setup = console(
      "parts circular-chamfered\nplace -0.8 -0.4 0\nlearn on\nget offset\n"
      "get learning\nparts no-such-parts\n");
  EXPECT_EQ(setup.exit_code, 1) << setup.text();  // the last line is refused
  ASSERT_EQ(setup.lines.size(), 6u) << setup.text();
  EXPECT_EQ(setup.lines[0], "OK parts circular-chamfered");
  EXPECT_EQ(setup.lines[1], "OK next insertion at -0.8 -0.4 0");
  EXPECT_EQ(setup.lines[2], "OK learning ON from the next insertion");
  EXPECT_EQ(setup.lines[3], "OK offset -0.800 -0.400 0.000");
  EXPECT_EQ(setup.lines[4], "OK learning ON");
  EXPECT_TRUE(setup.lines[5].starts_with("ERR bad-arguments parts no-such-parts: no "))
      << setup.lines[5];

  auto watcher = connect();  // a second client listens for the job's end meanwhile
  EXPECT_EQ(ask(watcher, "subscribe insert"), "OK subscribed to insert");
  EXPECT_EQ(reply("insert"), "OK started insert");
  const std::string idle = wait_idle();
  EXPECT_EQ(field(idle, "job"), "none") << idle;
  EXPECT_EQ(field(idle, "insertion"), "1") << idle;
  EXPECT_EQ(field(idle, "safety"), "none") << idle;

  const std::string event = next_event(watcher, "insert");
  EXPECT_TRUE(event.starts_with("EVENT insert done insertion 1 result=")) << event;
  const std::string result = field(event, "result");
  EXPECT_TRUE(kResults.count(result)) << event;
  EXPECT_GT(number_after(event, "motions"), 10) << event;  // it descended to the part at least
  EXPECT_GT(std::stod(field(event, "depth_mm")), 0.0) << event;
  // The same outcome for an operator who only polls.
  EXPECT_EQ(reply("result"), "OK insert " + event.substr(std::string("EVENT insert ").size()));
}

TEST_F(ConsoleEndToEnd, DrivesTheFirstInsertionsOfACampaignAndWritesItsReport) {
  EXPECT_TRUE(reply("campaign no-such-campaign")
                  .starts_with("ERR bad-arguments campaign no-such-campaign: no such file"));
  EXPECT_TRUE(reply("campaign circular-chamfered 0").starts_with("ERR bad-arguments "));
  EXPECT_TRUE(reply("campaign circular-chamfered 1 2").starts_with("ERR bad-arguments "));

  // Short insertions keep the test fast: the step limit applies to the campaign's insertions.
  EXPECT_EQ(reply("set max_steps 20"), "OK max_steps 20");
  const auto run = console("campaign circular-chamfered 2\n", "--wait-event campaign");
  ASSERT_EQ(run.exit_code, 0) << run.text() << daemon_->log();
  ASSERT_EQ(run.lines.size(), 2u) << run.text();
  const std::regex started(
      "OK started campaign circular-chamfered: 2 insertions from kb/pkb_taught_chamfered.csv, "
      "profile original; report (\\S+/campaign-001-circular-chamfered/report.json)");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(run.lines[0], m, started)) << run.lines[0];
  const std::filesystem::path report_file = m[1].str();
  const std::regex done(
      "EVENT campaign done circular-chamfered: ([0-2])/2 ok, profile original; report (\\S+)");
  std::smatch d;
  ASSERT_TRUE(std::regex_match(run.lines[1], d, done)) << run.lines[1];
  EXPECT_EQ(d[2].str(), report_file.string());

  ASSERT_TRUE(std::filesystem::exists(report_file)) << report_file;
  const auto j = nlohmann::json::parse(read_text(report_file));
  EXPECT_EQ(j["campaign"], "circular-chamfered");
  EXPECT_EQ(j["clock"], "sim");
  EXPECT_EQ(j["profile"], "original");
  ASSERT_EQ(j["insertions"].size(), 2u);
  int ok_count = 0;
  for (int k = 0; k < 2; ++k) {
    const auto& ins = j["insertions"][k];
    EXPECT_EQ(ins["index"], k + 1);
    EXPECT_EQ(ins["offset"], nlohmann::json::parse("[-0.8, -0.4, 0.0]"));
    EXPECT_EQ(ins["learning"], "ON");
    EXPECT_TRUE(kResults.count(ins["result"].get<std::string>())) << ins["result"];
    EXPECT_GT(ins["total_motions"].get<int>(), 10) << ins;  // both really ran,
    EXPECT_LE(ins["total_motions"].get<int>(), 20) << ins;  // under the console's step limit
    ok_count += ins["result"] == "ok";
  }
  EXPECT_EQ(std::to_string(ok_count), d[1].str());
  EXPECT_GT(j["alter"]["cycles"].get<int>(), 100);
  EXPECT_EQ(j["summary"]["grouped_by"], "group");
  ASSERT_EQ(j["summary"]["groups"].size(), 1u);
  EXPECT_EQ(j["summary"]["groups"][0]["insertions"], 2);
  EXPECT_TRUE(std::filesystem::exists(report_file.parent_path() / "traces" / "insertion-002.csv"));
  EXPECT_EQ(field(status(), "job"), "none");
}

TEST_F(ConsoleEndToEnd, SavesTheKnowledgeBaseToAFileThatLoadsAgain) {
  const auto file = dir_ / "out" / "saved-kb.csv";  // the KB directory: the daemon's --out
  EXPECT_EQ(reply("kb save saved-kb.csv"), "OK started kb");
  wait_idle();
  EXPECT_EQ(reply("result"), "OK kb done saved saved-kb.csv");
  ASSERT_TRUE(std::filesystem::exists(file));
  const auto kb = rac::nnc::parse_knowledge_base(read_text(file), file.string());
  EXPECT_EQ(std::to_string(kb.size()), field(status(), "kb"));

  EXPECT_EQ(reply("kb load saved-kb.csv"), "OK started kb");
  wait_idle();
  EXPECT_EQ(reply("result"), "OK kb done loaded saved-kb.csv");
  EXPECT_EQ(std::to_string(kb.size()), field(status(), "kb"));
  EXPECT_TRUE(reply("kb load missing.csv").starts_with("ERR bad-arguments kb load: no file "));
}

TEST_F(ConsoleEndToEnd, EStopRefusesMotionUntilReset) {
  EXPECT_EQ(reply("estop"), "OK safe state");
  const std::string held = status();
  EXPECT_EQ(field(held, "safety"), "estop") << held;
  EXPECT_EQ(reply("insert"),
            "ERR not-allowed safe state (estop): no motion until 'reset' clears it");
  EXPECT_TRUE(
      reply("campaign circular-chamfered 1").starts_with("ERR not-allowed safe state (estop)"));
  EXPECT_EQ(status(), held);  // nothing started
  EXPECT_NE(reply("faults").find("safety estop"), std::string::npos);

  EXPECT_EQ(reply("reset"), "OK started reset");
  const std::string after = wait_idle();
  EXPECT_EQ(reply("result"), "OK reset done cleared estop; still active");
  EXPECT_EQ(field(after, "safety"), "none") << after;
}

TEST_F(ConsoleEndToEnd, EStopDuringACampaignHoldsTheCellAndTheRestIsNotRun) {
  EXPECT_TRUE(reply("campaign circular-chamfered 2").starts_with("OK started campaign"));
  const auto until = std::chrono::steady_clock::now() + 60s;
  std::string s = status();
  while ((field(s, "job") != "campaign" || field(s, "step") == "0") &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(20ms);
    s = status();
  }
  ASSERT_EQ(field(s, "job"), "campaign") << s;  // the first insertion is moving
  EXPECT_EQ(reply("estop"), "OK safe state");
  const std::string after = wait_idle();
  // The campaign must not clear the operator's e-stop to go on with its next insertion.
  EXPECT_EQ(field(after, "safety"), "estop") << after;
  const std::string result = reply("result");
  const std::regex done(
      "OK campaign done circular-chamfered: 0/2 ok, profile original; report (\\S+)");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(result, m, done)) << result;
  const auto j = nlohmann::json::parse(read_text(m[1].str()));
  ASSERT_EQ(j["insertions"].size(), 2u);
  EXPECT_EQ(j["insertions"][0]["result"], "stopped");
  EXPECT_EQ(j["insertions"][1]["result"], "stopped");
  EXPECT_EQ(j["insertions"][1]["total_motions"], 0);
  EXPECT_EQ(j["insertions"][1]["comment"],
            "not run: operator stop (estop): the cell holds until 'reset'");
  EXPECT_EQ(reply("reset"), "OK started reset");
  EXPECT_EQ(field(wait_idle(), "safety"), "none");
}

TEST_F(ConsoleEndToEnd, InjectPlansAFaultSpecAndRefusesGarbage) {
  EXPECT_EQ(reply("inject nnc-stall@insertion=1,step=2:50ms"),
            "OK planned nnc-stall@insertion=1,step=2:50ms");
  EXPECT_NE(reply("faults").find("planned nnc-stall@insertion=1,step=2:50ms"), std::string::npos);
  const std::string garbage = reply("inject garbage");
  EXPECT_TRUE(std::regex_match(garbage, std::regex("ERR bad-arguments \\S.*"))) << garbage;
  EXPECT_NE(garbage.find("garbage"), std::string::npos) << garbage;
}

TEST_F(ConsoleEndToEnd, BadLinesGetErrWithACodeAndChangeNothing) {
  const std::string before = cell_status();
  const std::string settings_before =
      console("get offset\nget learning\nget parts\nget max_steps\n").text();

  const auto bad = console(
      "frobnicate\nplace 1 2\nplace a b c\nplace 99 0 0\nlearn sideways\n"
      "set max_steps\nset speed 3\nkb\ninsert now\n\"unterminated\n");
  EXPECT_EQ(bad.exit_code, 1) << bad.text();
  ASSERT_EQ(bad.lines.size(), 10u) << bad.text();
  EXPECT_TRUE(bad.lines[0].starts_with("ERR unknown-command ")) << bad.lines[0];
  const std::regex err("ERR (unknown-command|bad-arguments) \\S.*");
  for (const auto& line : bad.lines) EXPECT_TRUE(std::regex_match(line, err)) << line;

  auto raw = connect();
  const std::string too_long = "place " + std::string(294, '1');
  ASSERT_EQ(too_long.size(), 300u);
  EXPECT_EQ(ask(raw, too_long), "ERR line-too-long line of 300 bytes; the limit is 256");
  ASSERT_TRUE(raw.send_raw(std::string("sta\x01tus \xff\xfe\n", 11)));
  const auto binary = raw.read_reply().value_or("(closed)");
  EXPECT_TRUE(binary.starts_with("ERR bad-bytes ")) << binary;
  ASSERT_TRUE(raw.send_raw(std::string("\0\0\0\n", 4)));
  EXPECT_TRUE(raw.read_reply().value_or("(closed)").starts_with("ERR bad-bytes "));
  EXPECT_TRUE(ask(raw, "status").starts_with("OK clock=sim"));  // the session survived

  EXPECT_EQ(cell_status(), before);
  EXPECT_EQ(console("get offset\nget learning\nget parts\nget max_steps\n").text(),
            settings_before);
}

TEST_F(ConsoleEndToEnd, ServesTwoClientsAtOnceAndQuitClosesOnlyOne) {
  auto a = connect();
  auto b = connect();
  EXPECT_EQ(ask(a, "subscribe insert"), "OK subscribed to insert");
  EXPECT_EQ(ask(a, "place -0.8 -0.4 0"), "OK next insertion at -0.8 -0.4 0");
  EXPECT_EQ(ask(a, "set max_steps 15"), "OK max_steps 15");
  EXPECT_EQ(ask(a, "insert"), "OK started insert");
  // While A's insertion runs, B is served at once and sees it.
  const std::string during = ask(b, "status");
  EXPECT_EQ(field(during, "job"), "insert") << during;
  EXPECT_EQ(ask(b, "insert"), "ERR busy insert is running");
  EXPECT_EQ(ask(b, "campaign circular-chamfered 1"), "ERR busy insert is running");
  EXPECT_EQ(ask(b, "kb save x.csv"), "ERR busy insert is running");
  EXPECT_EQ(ask(b, "get offset"), "OK offset -0.800 -0.400 0.000");  // the session is shared
  EXPECT_EQ(ask(b, "quit"), "OK bye");
  EXPECT_FALSE(b.read_line().has_value());  // B's connection is closed

  const std::string event = next_event(a, "insert");
  EXPECT_TRUE(event.starts_with("EVENT insert done insertion 1 result=")) << event;
  EXPECT_TRUE(ask(a, "status").starts_with("OK clock=sim"));  // A is still served
  EXPECT_EQ(ask(a, "quit"), "OK bye");
  EXPECT_FALSE(a.read_line().has_value());
  EXPECT_EQ(field(status(), "job"), "none");  // and new clients still are
}

}  // namespace
