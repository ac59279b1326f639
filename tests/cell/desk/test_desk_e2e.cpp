// The desk end to end: the real `rac run --clock sim --desk 127.0.0.1:0` daemon (simulated cell,
// lock-step clock) and a Boost.Beast WebSocket client, as a browser would connect.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/cell/desk/desk_client.hpp"
#include "tests/cell/desk/desk_daemon.hpp"

namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using rac::test::TempDir;
using rac::test::desk::DeskDaemon;
using rac::test::desk::WsClient;

const std::string kToken = "e2e-desk-token-0123456789";

// The next message of `type` (others skipped), nullopt after `timeout`.
std::optional<json> next_of(WsClient& ws, const std::string& type,
                            std::chrono::milliseconds timeout,
                            const std::function<bool(const json&)>& also = {}) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until && !ws.closed()) {
    const auto m = ws.read(200ms);
    if (!m) continue;
    auto j = json::parse(*m);
    if (j["type"] == type && (!also || also(j))) return j;
  }
  return std::nullopt;
}

TEST(DeskEndToEnd, WrenchFramesArriveAtFiftyHertzAndStopBringsASafetyEvent) {
  TempDir dir;
  DeskDaemon daemon(dir, {"--desk", "127.0.0.1:0"});
  const auto port = daemon.wait_ready(90s);
  ASSERT_TRUE(port && *port != 0) << daemon.log();
  WsClient ws("127.0.0.1", *port, "/ws");
  ASSERT_TRUE(next_of(ws, "hello", 5s));

  // Two seconds of the stream: how many 10 ms buckets arrived, and over how much sample time.
  std::size_t buckets = 0, messages = 0;
  double first_t = -1, last_t = -1;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < 2s) {
    const auto m = ws.read(100ms);
    if (!m) continue;
    const auto j = json::parse(*m);
    if (j["type"] != "wrench" || j["t"].empty()) continue;
    ++messages;
    buckets += j["t"].size();
    if (first_t < 0) first_t = j["t"].front().get<double>();
    last_t = j["t"].back().get<double>();
  }
  const double real_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double sample_s = last_t - first_t;
  ASSERT_GT(sample_s, 0.5) << "simulated time barely moved: " << sample_s << " s in " << real_s
                           << " s";
  const double bucket_rate =
      static_cast<double>(buckets - 1) / sample_s;                     // per second of sample time
  const double message_rate = static_cast<double>(messages) / real_s;  // per second of real time
  std::printf(
      "desk stream: %zu buckets over %.2f s of sample time (%.1f Hz), %zu messages in %.2f s "
      "(%.1f Hz)\n",
      buckets, sample_s, bucket_rate, messages, real_s, message_rate);
  EXPECT_GE(bucket_rate, 50.0);
  if (sample_s >= 0.9 * real_s) {  // simulated time kept up with real time
    EXPECT_GE(message_rate, 50.0);
  }

  ws.send(R"({"cmd":"stop"})");
  const auto reply = next_of(ws, "reply", 10s);
  ASSERT_TRUE(reply);
  EXPECT_TRUE((*reply)["ok"].get<bool>()) << *reply;
  const auto event = next_of(ws, "event", 10s, [](const json& j) {
    return j["kind"] == "safety" &&
           j["text"].get<std::string>().find("operator_stop") != std::string::npos;
  });
  ASSERT_TRUE(event) << daemon.log();
  const auto status = next_of(
      ws, "status", 5s, [](const json& j) { return !j["safety"]["motion_allowed"].get<bool>(); });
  ASSERT_TRUE(status);
  ASSERT_EQ((*status)["safety"]["causes"].size(), 1u);
  EXPECT_EQ((*status)["safety"]["causes"][0]["words"], "operator stop: holding after the step");
}

TEST(DeskEndToEnd, InsertCampaignAndResetNeedTheDaemonsTokenStopDoesNot) {
  TempDir dir;
  DeskDaemon daemon(dir, {"--desk", "127.0.0.1:0", "--desk-token", kToken});
  const auto port = daemon.wait_ready(90s);
  ASSERT_TRUE(port && *port != 0) << daemon.log();
  WsClient ws("127.0.0.1", *port, "/ws");
  const auto hello = next_of(ws, "hello", 5s);
  ASSERT_TRUE(hello);
  EXPECT_TRUE((*hello)["token_set"].get<bool>());

  ws.send(R"({"cmd":"reset"})");
  auto r = next_of(ws, "reply", 10s);
  ASSERT_TRUE(r);
  EXPECT_FALSE((*r)["ok"].get<bool>());
  EXPECT_NE((*r)["text"].get<std::string>().find("'reset': wrong or missing token"),
            std::string::npos);
  ws.send(R"({"cmd":"set","args":["max_steps","5"],"token":")" + kToken + "\"}");
  r = next_of(ws, "reply", 10s);
  ASSERT_TRUE(r);
  EXPECT_FALSE((*r)["ok"].get<bool>()) << "the desk is not a second console";
  ws.send(R"({"cmd":"stop"})");
  r = next_of(ws, "reply", 10s);
  ASSERT_TRUE(r);
  EXPECT_TRUE((*r)["ok"].get<bool>());
  // The registry's own rules apply: in the safe state a campaign is refused by the console's
  // command, not by the desk.
  ws.send(R"({"cmd":"campaign","args":["circular-chamfered","1"],"token":")" + kToken + "\"}");
  r = next_of(ws, "reply", 10s);
  ASSERT_TRUE(r);
  EXPECT_FALSE((*r)["ok"].get<bool>());
  EXPECT_NE((*r)["text"].get<std::string>().find("ERR not-allowed safe state"), std::string::npos)
      << *r;
  ws.send(R"({"cmd":"reset","token":")" + kToken + "\"}");
  r = next_of(ws, "reply", 10s);
  ASSERT_TRUE(r);
  EXPECT_TRUE((*r)["ok"].get<bool>()) << *r;
  EXPECT_NE((*r)["text"].get<std::string>().find("OK started"), std::string::npos) << *r;
}

TEST(DeskEndToEnd, WithoutATokenTheDaemonRefusesTokenCommands) {
  TempDir dir;
  DeskDaemon daemon(dir, {"--desk", "0"});
  const auto port = daemon.wait_ready(90s);
  ASSERT_TRUE(port && *port != 0) << daemon.log();
  EXPECT_NE(daemon.log().find("rac: desk on http://127.0.0.1:"), std::string::npos);
  WsClient ws("127.0.0.1", *port, "/ws");
  ws.send(R"({"cmd":"insert","token":"anything-at-all-12345"})");
  const auto r = next_of(ws, "reply", 10s);
  ASSERT_TRUE(r);
  EXPECT_FALSE((*r)["ok"].get<bool>());
  EXPECT_NE((*r)["text"].get<std::string>().find("this daemon has none"), std::string::npos);
}

TEST(DeskEndToEnd, ANonLoopbackBindWithoutATokenRefusesToStart) {
  TempDir dir;
  DeskDaemon daemon(dir, {"--desk", "0.0.0.0:0"});
  const auto code = daemon.wait_exit(30s);
  ASSERT_TRUE(code) << daemon.log();
  EXPECT_EQ(*code, 1);
  const std::string log = daemon.log();
  EXPECT_NE(
      log.find("rac: --desk 0.0.0.0:0: refusing to serve beyond this machine without a token"),
      std::string::npos)
      << log;
  EXPECT_EQ(log.find("rac: console on"), std::string::npos);
}

TEST(DeskEndToEnd, ABadDeskAddressRefusesToStartNamingIt) {
  TempDir dir;
  DeskDaemon daemon(dir, {"--desk", "localhost:80"});
  const auto code = daemon.wait_exit(30s);
  ASSERT_TRUE(code) << daemon.log();
  EXPECT_EQ(*code, 1);
  EXPECT_NE(daemon.log().find("'localhost' is not an IPv4 address"), std::string::npos)
      << daemon.log();
}

TEST(DeskEndToEnd, TheDeskSectionOfRacTomlTurnsItOn) {
  TempDir dir;
  const auto config =
      rac::test::desk::config_copy(dir, {{"listen = \"\"", "listen = \"127.0.0.1:0\""}});
  DeskDaemon daemon(dir, {}, config);
  const auto port = daemon.wait_ready(90s);
  ASSERT_TRUE(port) << daemon.log();
  EXPECT_NE(*port, 0) << daemon.log();
  EXPECT_EQ(rac::test::desk::status_of(rac::test::desk::http_get(*port, "/")), 200);
}

}  // namespace
