// The desk server in this process, on a real socket, fed through a real DeskFeed the way the
// drain thread feeds it (samples, events): every bad input gets its refusal, a browser that
// never reads is dropped, and none of it leaves memory behind.
#include <gtest/gtest.h>
#include <malloc.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "io/console/command_registry.hpp"
#include "rt/cell/desk/desk_server.hpp"
#include "tests/cell/desk/desk_client.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using namespace std::chrono_literals;
using rac::cell::desk::DeskAssets;
using rac::cell::desk::DeskFeed;
using rac::cell::desk::DeskServer;
using rac::cell::desk::DeskServerConfig;
using rac::test::desk::body_of;
using rac::test::desk::http_exchange;
using rac::test::desk::http_get;
using rac::test::desk::status_of;
using rac::test::desk::WsClient;

const std::string kToken = "desk-test-token-0123456789";

// Feeds the DeskFeed from its own thread as the drain thread does: 8 samples per ms of
// sample time (8 kHz) with a spike now and then, and an event every 10 ms.
class Feeder {
 public:
  explicit Feeder(DeskFeed& feed) : thread_([this, &feed] { run(feed); }) {}
  Feeder(const Feeder&) = delete;
  Feeder& operator=(const Feeder&) = delete;
  ~Feeder() {
    stop_ = true;
    thread_.join();
  }

 private:
  void run(DeskFeed& feed) {
    rac::cell::WrenchSample s;
    for (std::uint64_t ms = 0; !stop_; ++ms) {
      for (int i = 0; i < 8; ++i) {
        s.seq++;
        s.t = static_cast<rac::rt::Nanos>(s.seq) * 125'000;
        s.w = {0.1, 0.2, -1.0 - 0.001 * static_cast<double>(ms % 100), 0, 0, 0};
        feed.on_sample(s);
      }
      if (ms % 10 == 0) feed.on_event("t=1.000 link test event " + std::string(200, 'x'));
      std::this_thread::sleep_for(1ms);
    }
  }
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Polls `done` until it holds or `timeout` passes (the server counts a refusal on its own
// thread, just after the client sees it).
bool eventually(const std::function<bool()>& done, std::chrono::milliseconds timeout = 3000ms) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

class DeskServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.add_simple("stop", "test stop", [this](const rac::console::CommandCall&) {
      ++stops_;
      return rac::console::Reply::success("holding");
    });
    registry_.add_simple("insert", "test insert", [this](const rac::console::CommandCall&) {
      ++inserts_;
      return rac::console::Reply::success("started");
    });
    registry_.add_simple("status", "test status", [](const rac::console::CommandCall&) {
      return rac::console::Reply::success("status");
    });
    DeskServerConfig c;
    c.token = kToken;
    c.max_connections = 16;
    c.max_queued_messages = 16;
    c.socket_send_buffer = 8 * 1024;
    c.io_timeout = 1500ms;
    server_ = std::make_unique<DeskServer>(
        c, feed_, DeskAssets::load(rac::test::source_dir() / "rt/cell/desk/www"),
        rac::cell::desk::DeskHooks{
            [] { return std::string(R"({"type":"status"})"); },
            [this](std::span<const std::string> words) { return registry_.dispatch(words, 1); }});
    server_->start();
    port_ = server_->port();
    ASSERT_NE(port_, 0);
  }

  // The next message of `type`, skipping others; nullopt after `timeout`.
  std::optional<nlohmann::json> next_of(WsClient& ws, const std::string& type,
                                        std::chrono::milliseconds timeout = 5000ms) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      const auto m = ws.read(200ms);
      if (!m) {
        if (ws.closed()) return std::nullopt;
        continue;
      }
      auto j = nlohmann::json::parse(*m);
      if (j["type"] == type) return j;
    }
    return std::nullopt;
  }

  // Every bad input once (the memory test repeats this).
  void every_bad_input() {
    EXPECT_EQ(status_of(http_exchange(port_, "NONSENSE\r\n\r\n")), 400);
    EXPECT_EQ(status_of(http_exchange(port_, "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " +
                                                 std::string(20000, 'a') + "\r\n\r\n")),
              431);
    EXPECT_EQ(status_of(http_exchange(
                  port_, "POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n\r\nhello")),
              413);
    EXPECT_EQ(status_of(http_get(port_, "/no-such-page")), 404);
    EXPECT_EQ(status_of(http_get(port_, "/../../etc/passwd")), 400);
    EXPECT_EQ(status_of(http_get(port_, "/vendor/%2e%2e/%2e%2e/etc/passwd")), 400);
    EXPECT_EQ(status_of(http_get(port_, "/vendor/..%2fdesk.js")), 400);
  }

  DeskFeed feed_;
  rac::console::CommandRegistry registry_;
  std::atomic<int> stops_{0}, inserts_{0};
  std::unique_ptr<DeskServer> server_;
  std::uint16_t port_ = 0;
};

TEST_F(DeskServerTest, ServesThePageItsScriptAndTheVendoredChartLibrary) {
  const auto page = http_get(port_, "/");
  EXPECT_EQ(status_of(page), 200);
  EXPECT_NE(page.find("Content-Type: text/html"), std::string::npos);
  EXPECT_NE(body_of(page).find("RAC cell desk"), std::string::npos);
  EXPECT_EQ(status_of(http_get(port_, "/desk.js")), 200);
  EXPECT_EQ(status_of(http_get(port_, "/vendor/uplot/uPlot.iife.min.js")), 200);
  EXPECT_EQ(status_of(http_get(port_, "/vendor/uplot/LICENSE")), 200);
  EXPECT_EQ(status_of(http_get(port_, "/report")), 200);
}

TEST_F(DeskServerTest, MalformedHttpGetsA400NamingTheProblem) {
  const auto r = http_exchange(port_, "GARBAGE \x01\x02 nonsense\r\n\r\n");
  EXPECT_EQ(status_of(r), 400) << r;
  EXPECT_NE(body_of(r).find("desk: malformed HTTP request"), std::string::npos) << r;
  EXPECT_TRUE(eventually([&] { return server_->stats().bad_requests >= 1; }));
}

TEST_F(DeskServerTest, AnOversizedRequestGetsA431AndABodyA413) {
  const auto big = http_exchange(
      port_, "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(64 * 1024, 'a') + "\r\n\r\n");
  EXPECT_EQ(status_of(big), 431) << big.substr(0, 200);
  EXPECT_NE(body_of(big).find("request too large (limit 8192 bytes"), std::string::npos);
  const auto body =
      http_exchange(port_, "POST /ws HTTP/1.1\r\nHost: x\r\nContent-Length: 4\r\n\r\nstop");
  EXPECT_EQ(status_of(body), 413) << body;
  EXPECT_TRUE(eventually([&] { return server_->stats().too_large == 2; }));
}

TEST_F(DeskServerTest, AnUnknownPathGetsA404AndOtherMethodsA405) {
  const auto r = http_get(port_, "/etc/passwd");
  EXPECT_EQ(status_of(r), 404);
  EXPECT_NE(body_of(r).find("desk: no such page: /etc/passwd"), std::string::npos);
  EXPECT_EQ(status_of(http_exchange(port_, "DELETE / HTTP/1.1\r\nHost: x\r\n\r\n")), 405);
  EXPECT_EQ(status_of(http_get(port_, "/wsx")), 404);
}

TEST_F(DeskServerTest, PathTraversalIsRefusedInEveryEncoding) {
  for (const char* path : {"/../rac.toml", "/vendor/../../../../etc/passwd", "/%2e%2e/etc/passwd",
                           "/vendor/%2E%2E%2Fdesk.js", "/..\\..\\etc", "/a/..%5c..%5cb"}) {
    const auto r = http_get(port_, path);
    EXPECT_EQ(status_of(r), 400) << path << "\n" << r;
    EXPECT_NE(body_of(r).find("desk: path traversal refused"), std::string::npos) << path;
  }
  EXPECT_TRUE(eventually([&] { return server_->stats().traversal == 6; }));
}

TEST_F(DeskServerTest, AClientThatNeverFinishesItsRequestIsClosedAfterTheTimeout) {
  const auto start = std::chrono::steady_clock::now();
  const auto r = http_exchange(port_, "GET / HTTP/1.1\r\nHost: x\r\n", 8000ms);  // never ends
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_TRUE(r.empty()) << r;  // closed, not answered: it never asked for anything
  EXPECT_LT(took, 6000ms) << "closed only by the test's own timeout";
  EXPECT_TRUE(eventually([&] { return server_->stats().timeouts == 1; }));
  EXPECT_EQ(status_of(http_get(port_, "/")), 200);
}

TEST_F(DeskServerTest, TwoHundredConnectionsAtOnceGetServedOrA503AndTheDeskRecovers) {
  std::vector<int> fds;
  for (int i = 0; i < 200; ++i) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port_);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0) << i;
    fds.push_back(fd);
  }
  // The desk accepts them all; beyond 16 open ones each gets a 503 and is closed at once.
  int refused = 0;
  for (const int fd : fds) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 3000) == 1) {
      char buf[512] = {};
      const auto n = ::recv(fd, buf, sizeof buf - 1, 0);
      if (n > 0 && std::string(buf).find("503") != std::string::npos) {
        ++refused;
        EXPECT_NE(std::string(buf).find("too many connections (limit 16)"), std::string::npos);
      }
    }
  }
  EXPECT_GE(refused, 200 - 16);
  EXPECT_TRUE(eventually(
      [&] { return server_->stats().refused_busy == static_cast<std::uint64_t>(refused); }));
  for (const int fd : fds) ::close(fd);
  // All closed: the desk serves again.
  for (int i = 0; i < 100 && server_->stats().connections_open > 0; ++i)
    std::this_thread::sleep_for(20ms);
  EXPECT_EQ(server_->stats().connections_open, 0u);
  EXPECT_EQ(status_of(http_get(port_, "/")), 200);
}

TEST_F(DeskServerTest, StreamsDecimatedWrenchFramesWithSpikesKept) {
  Feeder feeder(feed_);
  WsClient ws("127.0.0.1", port_, "/ws");
  const auto hello = next_of(ws, "hello");
  ASSERT_TRUE(hello);
  EXPECT_EQ((*hello)["force_limit_lb"], 15.0);
  const auto w = next_of(ws, "wrench");
  ASSERT_TRUE(w);
  ASSERT_FALSE((*w)["t"].empty());
  const auto lo = (*w)["lo"][0];
  const auto hi = (*w)["hi"][0];
  EXPECT_LE(lo[2].get<double>(), hi[2].get<double>());
  EXPECT_NEAR(hi[6].get<double>(),
              std::sqrt(0.01 + 0.04 + lo[2].get<double>() * lo[2].get<double>()), 0.2);
}

TEST_F(DeskServerTest, StopNeedsNoTokenInsertNeedsTheRightOneAndOtherCommandsAreRefused) {
  WsClient ws("127.0.0.1", port_, "/ws");
  ws.send(R"({"cmd":"stop"})");
  auto r = next_of(ws, "reply");
  ASSERT_TRUE(r);
  EXPECT_TRUE((*r)["ok"].get<bool>()) << *r;
  EXPECT_EQ(stops_, 1);
  ws.send(R"({"cmd":"insert"})");
  r = next_of(ws, "reply");
  ASSERT_TRUE(r);
  EXPECT_FALSE((*r)["ok"].get<bool>());
  EXPECT_NE((*r)["text"].get<std::string>().find("wrong or missing token"), std::string::npos);
  ws.send(R"({"cmd":"insert","token":"desk-test-token-wrong"})");
  r = next_of(ws, "reply");
  ASSERT_TRUE(r);
  EXPECT_FALSE((*r)["ok"].get<bool>());
  EXPECT_EQ(inserts_, 0);
  ws.send(R"({"cmd":"insert","token":")" + kToken + R"("})");
  r = next_of(ws, "reply");
  ASSERT_TRUE(r);
  EXPECT_TRUE((*r)["ok"].get<bool>()) << *r;
  EXPECT_EQ(inserts_, 1);
  ws.send(R"({"cmd":"status","token":")" + kToken + R"("})");
  r = next_of(ws, "reply");
  ASSERT_TRUE(r);
  EXPECT_FALSE((*r)["ok"].get<bool>());
  EXPECT_NE((*r)["text"].get<std::string>().find("not available from the desk"), std::string::npos);
  ws.send("this is not json");
  r = next_of(ws, "reply");
  ASSERT_TRUE(r);
  EXPECT_NE((*r)["text"].get<std::string>().find("not a JSON object"), std::string::npos);
}

TEST_F(DeskServerTest, AnOversizedFrameClosesTheStreamWithTooBig) {
  WsClient ws("127.0.0.1", port_, "/ws");
  ws.send(std::string(R"({"cmd":"stop","args":[")") + std::string(10000, 'a') + "\"]}");
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (!ws.closed() && std::chrono::steady_clock::now() < until) (void)ws.read(200ms);
  ASSERT_TRUE(ws.closed());
  EXPECT_EQ(ws.close_code(), 1009);
  EXPECT_EQ(stops_, 0);
  EXPECT_TRUE(eventually([&] { return server_->stats().ws_bad_frames == 1; }));
}

TEST_F(DeskServerTest, AWebSocketFromAnotherOriginIsRefused) {
  const auto r =
      http_exchange(port_,
                    "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
                    "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                    "Sec-WebSocket-Version: 13\r\nOrigin: http://evil.example\r\n\r\n");
  EXPECT_EQ(status_of(r), 403) << r;
}

TEST_F(DeskServerTest, ABrowserThatNeverReadsIsDroppedWhileOthersKeepGettingFrames) {
  Feeder feeder(feed_);
  WsClient stuck("127.0.0.1", port_, "/ws", 4096);  // connects, then never reads
  WsClient reader("127.0.0.1", port_, "/ws");
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (server_->stats().ws_dropped_slow == 0 && std::chrono::steady_clock::now() < until) {
    (void)reader.read(100ms);
  }
  EXPECT_EQ(server_->stats().ws_dropped_slow, 1u);
  EXPECT_TRUE(next_of(reader, "wrench"));  // the healthy one was not held up
  EXPECT_TRUE(eventually([&] { return server_->stats().ws_clients == 1; }));
}

TEST_F(DeskServerTest, BadInputCostsNoMemoryThatStays) {
  every_bad_input();  // warm-up: first-use allocations (Beast's, the allocator's own)
  const auto before = mallinfo2().uordblks;
  for (int round = 0; round < 5; ++round) every_bad_input();
  for (int i = 0; i < 50 && server_->stats().connections_open > 0; ++i)
    std::this_thread::sleep_for(20ms);
  const auto after = mallinfo2().uordblks;
  EXPECT_EQ(server_->stats().connections_open, 0u);
  EXPECT_LT(static_cast<long>(after) - static_cast<long>(before), 64 * 1024)
      << "in use before " << before << " after " << after;
}

}  // namespace
