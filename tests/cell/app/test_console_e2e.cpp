// The operator console end to end: each test starts the real `rac run` daemon (simulated cell,
// lock-step clock) on a socket in its own temporary directory and does what an operator does,
// through real `rac-console` pipe invocations, or through the socket directly where one
// session needs several lines in a row (subscriptions, raw bytes, two clients at once).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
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
#include "rt/core/process/child_process.hpp"
#include "tests/support/temp_dir.hpp"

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
      : socket_(dir / "console.sock"),
        log_(dir / "daemon.log"),
        child_(rac::rt::SpawnOptions{
            .argv = {(rac::test::bin_dir() / "rac").string(), "run", "--clock", "sim", "--socket",
                     socket_.string(), "--config-dir",
                     (rac::test::source_dir() / "config").string(), "--out",
                     (dir / "out").string()},
            .out = rac::rt::Stdio::to_file(log_),
            .err = rac::rt::Stdio::same_as_stdout()}) {}
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  ~Daemon() { (void)child_.stop(10s); }

  /// Waits until the console accepts connections; false (and the log) when it never does.
  [[nodiscard]] bool wait_ready(std::chrono::seconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (child_.running() && std::chrono::steady_clock::now() < until) {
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
  std::filesystem::path socket_;
  std::filesystem::path log_;
  rac::rt::ChildProcess child_;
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
    rac::rt::SpawnOptions o{.argv = {(rac::test::bin_dir() / "rac-console").string(), "--socket",
                                     daemon_->socket().string()},
                            .err = rac::rt::Stdio::same_as_stdout()};
    std::istringstream words(options);
    for (std::string w; words >> w;) o.argv.push_back(w);
    const auto out = rac::rt::run_to_end(o, input, 120s);
    ConsoleRun r;
    std::istringstream text(out.out);
    for (std::string line; std::getline(text, line);) r.lines.push_back(line);
    r.exit_code = out.status.code;
    return r;
  }

  /// The reply to one command sent through rac-console.
  std::string reply(const std::string& command) {
    const auto r = console(command + "\n");
    return r.lines.empty() ? "(no reply, exit " + std::to_string(r.exit_code) + ")"
                           : r.lines.back();
  }

  std::string status() { return reply("status"); }
  /// Every line of the reply to one command, joined with '\n'.
  std::string reply_lines(const std::string& command) { return console(command + "\n").text(); }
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

  // help is a multi-line reply: one "OK- usage  summary" line per command, then a final OK line.
  const std::string help = ask(c, "help");
  std::vector<std::string> lines;
  std::istringstream split(help);
  for (std::string line; std::getline(split, line);) lines.push_back(line);
  ASSERT_GT(lines.size(), 30u) << help;
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    EXPECT_TRUE(lines[i].starts_with("OK- ")) << lines[i];
    EXPECT_LT(lines[i].size(), 240u) << "readable lines: " << lines[i];
  }
  EXPECT_EQ(lines.back(),
            "OK " + std::to_string(lines.size() - 1) + " commands; 'help <command>' shows one");
  for (const char* usage : {"status",
                            "result",
                            "bias",
                            "learn on|off|start|stop",
                            "kb load <file>",
                            "kb save <file> [--force]",
                            "kb show",
                            "teach X+|X-|Y+|Y-|Z+|Z-|Rx+|Rx-|Ry+|Ry-|Rz+|Rz-",
                            "place <dx> <dy> <drz>",
                            "parts <name>",
                            "insert",
                            "campaign <file> [<insertions>]",
                            "stop",
                            "estop",
                            "reset",
                            "get learning|parts|offset|max_steps|end_depth_mm",
                            "set max_steps|end_depth_mm <value>",
                            "latency",
                            "faults",
                            "inject <spec>",
                            "robotmode",
                            "safetystatus",
                            "wrench [lb|si]",
                            "control take",
                            "acknowledge estop",
                            "jobs queue on|off",
                            "help [<command>]",
                            "quit"}) {
    const bool listed = std::any_of(lines.begin(), lines.end(), [&](const std::string& l) {
      return l.starts_with("OK- " + std::string(usage) + "  ");
    });
    EXPECT_TRUE(listed) << usage << " missing from:\n" << help;
  }
  const std::string one = ask(c, "help campaign");
  EXPECT_TRUE(one.starts_with("OK- usage: campaign <file> [<insertions>]\nOK-   run a campaign"))
      << one;
  EXPECT_NE(one.find("first N insertions"), std::string::npos) << one;
  EXPECT_TRUE(
      one.ends_with("\nOK campaign <file> [<insertions>] -- run a campaign "
                    "(config/campaigns/NAME.toml or a path) from its knowledge base, only "
                    "the first N insertions when given (report JSON under the daemon's "
                    "--out)"))
      << one;
  EXPECT_TRUE(ask(c, "help estop").find("\nOK-   served to every client") != std::string::npos);
  EXPECT_EQ(ask(c, "help frobnicate"),
            "ERR unknown-command 'frobnicate' is not a command; 'help' lists them");
  EXPECT_TRUE(ask(c, "status").starts_with("OK clock=sim"));  // framing intact after help
  // A pipe client prints every line of the reply and counts it as one reply.
  const auto piped = console("help\nstatus\n");
  EXPECT_EQ(piped.exit_code, 0) << piped.text();
  ASSERT_EQ(piped.lines.size(), lines.size() + 1) << piped.text();
  EXPECT_TRUE(piped.lines.back().starts_with("OK clock=sim")) << piped.text();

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
  const std::string result = field(event, "result");
  // A job's end says done when the insertion succeeded, failed when it did not.
  EXPECT_TRUE(event.starts_with(result == "ok" ? "EVENT insert done insertion 1 result="
                                               : "EVENT insert failed insertion 1 result="))
      << event;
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
  auto watcher = connect();  // per-insertion and progress events, as a live view would take them
  EXPECT_EQ(ask(watcher, "subscribe insertion progress"), "OK subscribed to insertion progress");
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

  // Each insertion's event, then the campaign's progress, in order; the same results as the
  // report's.
  int ok_so_far = 0;
  for (int k = 1; k <= 2; ++k) {
    const std::string ins = watcher.read_line().value_or("(closed)");
    ASSERT_TRUE(ins.starts_with("EVENT insertion job=campaign campaign=circular-chamfered "))
        << ins;
    EXPECT_EQ(field(ins, "index"), std::to_string(k)) << ins;
    EXPECT_EQ(field(ins, "of"), "2") << ins;
    EXPECT_EQ(field(ins, "ran"), "yes") << ins;
    const auto& in_report = j["insertions"][k - 1];
    EXPECT_EQ(field(ins, "result"), in_report["result"].get<std::string>()) << ins;
    EXPECT_EQ(field(ins, "motions"), std::to_string(in_report["total_motions"].get<int>())) << ins;
    ok_so_far += field(ins, "result") == "ok";
    const std::string progress = watcher.read_line().value_or("(closed)");
    EXPECT_EQ(progress, "EVENT progress job=campaign campaign=circular-chamfered done=" +
                            std::to_string(k) + " of=2 ok=" + std::to_string(ok_so_far) +
                            " failed=" + std::to_string(k - ok_so_far));
  }
}

TEST_F(ConsoleEndToEnd, BackToBackJobsQueueAndAFailedJobExitsNonZero) {
  // Two steps cannot reach the hole: each insertion ends at the step limit, a failed job.
  EXPECT_EQ(reply("set max_steps 2"), "OK max_steps 2");
  const auto run = console("insert\ninsert\n", "--wait-event insert");
  EXPECT_EQ(run.exit_code, 1) << run.text();
  ASSERT_GE(run.lines.size(), 4u) << run.text();
  EXPECT_EQ(run.lines[0], "OK started insert");
  EXPECT_TRUE(std::regex_match(
      run.lines[1],
      std::regex("OK (started insert|queued insert \\(1 ahead; insert is running\\))")))
      << run.text();
  int failed = 0;
  for (const auto& line : run.lines) {
    if (line.starts_with("EVENT insert failed insertion ")) {
      EXPECT_EQ(field(line, "result"), "timeout") << line;
      ++failed;
    }
  }
  EXPECT_EQ(failed, 2) << "it waited for both queued jobs: " << run.text();

  // A job that succeeds exits 0.
  const auto bias = console("bias\n", "--wait-event bias");
  EXPECT_EQ(bias.exit_code, 0) << bias.text();
  EXPECT_EQ(bias.lines.back(), "EVENT bias done biased") << bias.text();
  // A refused command starts nothing to wait for: no hang, exit 1.
  const auto refused = console("campaign no-such-campaign\n", "--wait-event campaign");
  EXPECT_EQ(refused.exit_code, 1) << refused.text();

  // The queue is bounded; a client that asks not to wait is refused at once.
  auto a = connect();
  EXPECT_EQ(ask(a, "set max_steps 200"), "OK max_steps 200");
  EXPECT_EQ(ask(a, "insert"), "OK started insert");
  for (int k = 1; k <= 8; ++k) {
    EXPECT_TRUE(ask(a, "bias").starts_with("OK queued bias (" + std::to_string(k) + " ahead"));
  }
  EXPECT_EQ(ask(a, "bias"), "ERR busy insert is running and 8 jobs wait (the queue's limit)");
  EXPECT_EQ(ask(a, "jobs show"),
            "OK running=insert waiting=8 limit=8 bias bias bias bias bias bias bias bias");
  EXPECT_EQ(ask(a, "subscribe bias"), "OK subscribed to bias");
  EXPECT_EQ(ask(a, "jobs cancel"), "OK cancelled 8 waiting job(s)");
  EXPECT_EQ(next_event(a, "bias"), "EVENT bias cancelled by 'jobs cancel'");
  EXPECT_EQ(ask(a, "jobs queue off"), "OK jobs queue off: a job while another runs gets ERR busy");
  EXPECT_EQ(ask(a, "bias"), "ERR busy insert is running");
  EXPECT_EQ(ask(a, "stop"), "OK holding after the present step");
}

TEST_F(ConsoleEndToEnd, KbShowShowsTheKnowledgeBaseItsCategoriesAndChecksum) {
  const std::string shown = reply_lines("kb show");
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(shown, m,
                        std::regex("OK kb pairs=([0-9]+) pkb=([0-9]+) learnt=0 categories=([0-9]+) "
                                   "checksum=([0-9a-f]{16})\n")))
      << shown;
  const int pairs = std::stoi(m[1].str());
  const int categories = std::stoi(m[3].str());
  const std::string checksum = m[4].str();
  EXPECT_EQ(m[1].str(), m[2].str());
  EXPECT_EQ(std::to_string(pairs), field(status(), "kb"));
  EXPECT_NE(shown.find("OK- file " +
                       (rac::test::source_dir() / "config" / "kb" / "pkb_chamfered.csv").string()),
            std::string::npos)
      << shown;
  EXPECT_NE(shown.find("OK- checksum fnv1a64 " + checksum), std::string::npos) << shown;
  EXPECT_NE(shown.find("OK- as of start-up"), std::string::npos) << shown;
  // One line per motion; the per-motion pairs and categories add up to the totals.
  int motion_lines = 0, pair_sum = 0, category_sum = 0;
  const std::regex motion(
      "OK- motion \\S+ pairs ([0-9]+) \\(pkb [0-9]+, learnt 0\\) categories ([0-9]+)");
  std::istringstream in(shown);
  for (std::string line; std::getline(in, line);) {
    std::smatch mm;
    if (!std::regex_match(line, mm, motion)) continue;
    ++motion_lines;
    pair_sum += std::stoi(mm[1].str());
    category_sum += std::stoi(mm[2].str());
  }
  EXPECT_EQ(motion_lines, 12) << shown;
  EXPECT_EQ(pair_sum, pairs);
  EXPECT_EQ(category_sum, categories);
  // The checksum is the one a saved file of this knowledge base carries.
  EXPECT_EQ(console("kb save shown.csv\n", "--wait-event kb").exit_code, 0);
  EXPECT_NE(read_text(dir_ / "out" / "shown.csv").find("checksum,fnv1a64," + checksum),
            std::string::npos);
  EXPECT_NE(reply_lines("kb show").find("OK- as of the end of job kb"), std::string::npos);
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

TEST_F(ConsoleEndToEnd, AnswersOneWordStateQueriesAndThePresentWrench) {
  EXPECT_EQ(reply("robotmode"), "OK IDLE");
  EXPECT_EQ(reply("safetystatus"), "OK NORMAL");
  const std::regex lb(
      "OK fx=(-?[0-9]+\\.[0-9]{3}) fy=\\S+ fz=\\S+ mx=\\S+ my=\\S+ mz=\\S+ force_unit=lb "
      "moment_unit=lb_in flags=0x[0-9a-f]+ seq=([0-9]+) t=\\S+ flag_words=.+");
  const std::string first = reply("wrench");
  std::smatch m;
  ASSERT_TRUE(std::regex_match(first, m, lb)) << first;
  EXPECT_LT(std::abs(std::stod(m[1].str())), 15.0) << first;  // free space, under the limit
  EXPECT_GT(std::stoull(m[2].str()), 0u) << first;  // a real sample, not the empty initial one
  const std::string si = reply("wrench si");
  EXPECT_TRUE(std::regex_match(
      si, std::regex("OK fx=\\S+ fy=\\S+ fz=\\S+ mx=\\S+ my=\\S+ mz=\\S+ force_unit=N "
                     "moment_unit=N_m flags=.*")))
      << si;
  EXPECT_TRUE(reply("wrench kg").starts_with("ERR bad-arguments ")) << "units are lb or si";

  EXPECT_EQ(reply("stop"), "OK holding after the present step");
  EXPECT_EQ(reply("safetystatus"), "OK OPERATOR_STOP");
  EXPECT_EQ(reply("estop"), "OK safe state");
  EXPECT_EQ(reply("safetystatus"), "OK EMERGENCY_STOP");  // the most severe of the two
  EXPECT_EQ(reply("robotmode"), "OK IDLE");
}

TEST_F(ConsoleEndToEnd, StatusAndGetLearningReadOneField) {
  EXPECT_EQ(field(status(), "learning"), "ON");
  for (const std::string state : {"OFF", "START", "STOP", "ON"}) {
    std::string lower = state;
    for (auto& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    EXPECT_EQ(reply("learn " + lower), "OK learning " + state + " from the next insertion");
    EXPECT_EQ(reply("get learning"), "OK learning " + state);
    EXPECT_EQ(field(status(), "learning"), state);
  }
}

TEST_F(ConsoleEndToEnd, EStopRefusesMotionUntilReset) {
  EXPECT_EQ(reply("estop"), "OK safe state");
  const std::string held = cell_status();
  EXPECT_EQ(field(held, "safety"), "estop") << held;
  EXPECT_EQ(reply("insert"),
            "ERR not-allowed safe state (estop): no motion until 'reset' clears it");
  EXPECT_TRUE(
      reply("campaign circular-chamfered 1").starts_with("ERR not-allowed safe state (estop)"));
  EXPECT_EQ(cell_status(), held);  // nothing started
  EXPECT_NE(reply("faults").find("safety estop"), std::string::npos);

  // A plain reset leaves the e-stop: it needs the controlling client's acknowledgement.
  EXPECT_EQ(reply("reset"), "OK started reset");
  EXPECT_EQ(field(wait_idle(), "safety"), "estop");
  EXPECT_EQ(reply("result"),
            "OK reset failed cleared; still active estop (the e-stop needs 'acknowledge estop' "
            "from the client holding control)");
  EXPECT_EQ(reply("acknowledge estop"),
            "ERR not-allowed an e-stop is acknowledged only by the client holding control: send "
            "'control take' first");
  const auto ack = console("control take\nacknowledge estop\n", "--wait-event reset");
  EXPECT_EQ(ack.exit_code, 0) << ack.text();
  const std::string after = wait_idle();
  EXPECT_EQ(reply("result"), "OK reset done acknowledged estop; cleared estop; still active");
  EXPECT_EQ(field(after, "safety"), "none") << after;
  EXPECT_EQ(reply("acknowledge estop"),
            "ERR not-allowed an e-stop is acknowledged only by the client holding control: send "
            "'control take' first");
}

TEST_F(ConsoleEndToEnd, OneClientHoldsControlTheOthersAreReadOnlyAndADisconnectFreesIt) {
  auto a = connect();
  auto b = connect();
  EXPECT_EQ(ask(b, "subscribe control"), "OK subscribed to control");
  EXPECT_EQ(ask(a, "control show"), "OK control free");
  const std::string taken = ask(a, "control take");
  ASSERT_TRUE(std::regex_match(taken, std::regex("OK control taken: client ([0-9]+); the other "
                                                 "clients are read-only")))
      << taken;
  const std::string a_id =
      taken.substr(std::string("OK control taken: client ").size(),
                   taken.find(';') - std::string("OK control taken: client ").size());
  EXPECT_EQ(next_event(b, "control"), "EVENT control taken by client " + a_id);
  EXPECT_EQ(ask(a, "control show"), "OK control client " + a_id + " (you)");
  EXPECT_EQ(ask(b, "control show"), "OK control client " + a_id);

  // B reads, and is refused everything that changes the cell, with the reason; nothing changes.
  const std::string before = cell_status();
  const std::string read_only = "ERR not-allowed read-only: client " + a_id +
                                " holds control (it sends 'control release' or disconnects; then "
                                "'control take')";
  for (const char* change :
       {"insert", "place 1 1 0", "learn off", "set max_steps 5", "reset", "kb save b.csv",
        "campaign circular-chamfered 1", "bias", "jobs cancel",
        "inject nnc-stall@insertion=1,step=2:50ms", "parts circular-chamfered"}) {
    EXPECT_EQ(ask(b, change), read_only) << change;
  }
  EXPECT_EQ(ask(b, "control take"), "ERR not-allowed client " + a_id +
                                        " holds control; it must 'control release' or disconnect "
                                        "first");
  EXPECT_EQ(ask(b, "control release"),
            "ERR not-allowed you do not hold control; client " + a_id + " does");
  EXPECT_TRUE(ask(b, "status").starts_with("OK clock=sim"));
  EXPECT_EQ(ask(b, "get learning"), "OK learning ON");
  EXPECT_EQ(cell_status(), before);

  // Anyone may stop the cell; only the controlling client acknowledges the e-stop.
  EXPECT_EQ(ask(b, "estop"), "OK safe state");
  EXPECT_EQ(ask(b, "acknowledge estop"), "ERR not-allowed read-only: client " + a_id +
                                             " holds control, and only it acknowledges the e-stop");

  // A goes away: control is free, the cell stays in its safe state.
  EXPECT_EQ(ask(a, "quit"), "OK bye");
  EXPECT_EQ(next_event(b, "control"),
            "EVENT control free: client " + a_id + " disconnected; the cell stays as it is");
  EXPECT_EQ(ask(b, "safetystatus"), "OK EMERGENCY_STOP");
  EXPECT_EQ(ask(b, "control show"), "OK control free");
  EXPECT_EQ(ask(b, "acknowledge estop"),
            "ERR not-allowed an e-stop is acknowledged only by the client holding control: send "
            "'control take' first");
  EXPECT_TRUE(ask(b, "control take").starts_with("OK control taken: client "));
  EXPECT_EQ(ask(b, "subscribe reset"), "OK subscribed to control reset");
  EXPECT_EQ(ask(b, "acknowledge estop"), "OK started reset");
  EXPECT_EQ(next_event(b, "reset"),
            "EVENT reset done acknowledged estop; cleared estop; still active");
  EXPECT_EQ(ask(b, "safetystatus"), "OK NORMAL");
  EXPECT_EQ(ask(b, "control release"), "OK control released");
  EXPECT_EQ(ask(b, "acknowledge estop"),
            "ERR not-allowed an e-stop is acknowledged only by the "
            "client holding control: send 'control take' first");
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
  EXPECT_EQ(console("control take\nacknowledge estop\n", "--wait-event reset").exit_code, 0);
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
  EXPECT_EQ(ask(b, "robotmode"), "OK RUNNING");
  EXPECT_EQ(ask(b, "jobs queue off"), "OK jobs queue off: a job while another runs gets ERR busy");
  EXPECT_EQ(ask(b, "insert"), "ERR busy insert is running");
  EXPECT_EQ(ask(b, "campaign circular-chamfered 1"), "ERR busy insert is running");
  EXPECT_EQ(ask(b, "kb save x.csv"), "ERR busy insert is running");
  EXPECT_EQ(ask(b, "get offset"), "OK offset -0.800 -0.400 0.000");  // the session is shared
  EXPECT_EQ(ask(b, "quit"), "OK bye");
  EXPECT_FALSE(b.read_line().has_value());  // B's connection is closed

  const std::string event = next_event(a, "insert");
  EXPECT_TRUE(
      std::regex_search(event, std::regex("^EVENT insert (done|failed) insertion 1 result=")))
      << event;
  EXPECT_TRUE(ask(a, "status").starts_with("OK clock=sim"));  // A is still served
  EXPECT_EQ(ask(a, "quit"), "OK bye");
  EXPECT_FALSE(a.read_line().has_value());
  EXPECT_EQ(field(status(), "job"), "none");  // and new clients still are
}

// Issue 14 items 5 and 6 through the console: knowledge-base paths stay in the KB directory (no
// absolute path, no '..', no symlink out of it), a save never replaces a file that is not a
// knowledge base without --force, and a load error never echoes a foreign file's content.
TEST_F(ConsoleEndToEnd, KbPathsOutsideTheKbDirectoryAndForeignFilesAreRefusedAndLeftAsTheyWere) {
  const auto kb_dir = dir_ / "out";  // the KB directory: the daemon's --out
  const std::string refused = "ERR not-allowed knowledge base '";
  EXPECT_TRUE(reply("kb save ../escaped.csv").starts_with(refused + "../escaped.csv': '..'"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "escaped.csv"));
  const auto outside = dir_ / "absolute.csv";
  EXPECT_TRUE(reply("kb save " + outside.string()).starts_with(refused + outside.string()));
  EXPECT_FALSE(std::filesystem::exists(outside));
  std::filesystem::create_symlink(dir_.path(), kb_dir / "link");
  EXPECT_TRUE(reply("kb save link/through.csv").starts_with(refused + "link/through.csv'"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "through.csv"));

  const auto notes = kb_dir / "notes.txt";
  std::ofstream(notes) << "SECRET=operator notes, not a knowledge base\n";
  const std::string no_force = reply("kb save notes.txt");
  EXPECT_TRUE(no_force.starts_with("ERR not-allowed kb save ")) << no_force;
  EXPECT_NE(no_force.find("add --force to replace it"), std::string::npos) << no_force;
  EXPECT_EQ(read_text(notes), "SECRET=operator notes, not a knowledge base\n");

  const std::string load = reply("kb load notes.txt");
  EXPECT_EQ(load.find("SECRET"), std::string::npos) << load;
  wait_idle();
  const std::string result = reply("result");
  EXPECT_EQ(result.find("SECRET"), std::string::npos) << result;
  EXPECT_NE(result.find("notes.txt"), std::string::npos) << result;  // it names the file
}

}  // namespace
