// A client that stops reading must never hold up the server or the other clients: its output
// queue is bounded and it is disconnected, with a log line, when the queue would overflow
// (console_server.hpp). A client that goes away is closed once (ServerConfig::on_disconnect
// once for its id), its slot freed, and the log line says what the socket reported; each
// test sets up its outcome with an event (the reply waiting in the client's socket, or read),
// so no outcome depends on which thread the machine ran first.
#include <gtest/gtest.h>
#include <poll.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "tests/console/console_client_helpers.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console::test {
namespace {

// The ids the server closed, in order (ServerConfig::on_disconnect, on the server thread).
class Disconnects {
 public:
  void install(ServerConfig& config) {
    config.on_disconnect = [this](ClientId id) {
      const std::lock_guard lock(mutex_);
      ids_.push_back(id);
      changed_.notify_all();
    };
  }
  /// The ids closed once `n` were (waits; the deadline only guards a hang).
  std::vector<ClientId> wait_for(std::size_t n) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, std::chrono::seconds(60), [&] { return ids_.size() >= n; });
    return ids_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<ClientId> ids_;
};

ServerConfig small_queue(Disconnects& disconnects) {
  ServerConfig config;
  config.max_output_bytes = 2 * kMaxReplyBytes;  // the minimum, so the test overflows it fast
  disconnects.install(config);
  return config;
}

// Blocks until bytes wait unread in the client's socket (poll, nothing read).
bool bytes_waiting(const ClientConnection& connection) {
  pollfd p{connection.fd(), POLLIN, 0};
  return ::poll(&p, 1, 60'000) == 1 && (p.revents & POLLIN) != 0;
}

TEST(ConsoleSlowClients, ASubscriberThatNeverReadsIsDroppedAndOthersAreServed) {
  Disconnects disconnects;
  ServerUnderTest cell_server(small_queue(disconnects));
  auto deaf = greeted(cell_server.socket);
  EXPECT_EQ(ask(deaf, "subscribe"), "OK subscribed to all events");
  auto operator_client = greeted(cell_server.socket);
  const std::string payload(1000, 'p');
  // Far more than the kernel's socket buffer plus the 32 KiB queue could hold: 8 MB.
  for (int i = 0; i < 8000; ++i) cell_server.server->publish_event("telemetry", payload);
  ASSERT_TRUE(cell_server.log.wait_for("not reading its replies"));
  EXPECT_TRUE(cell_server.log.contains("limit 32768"));
  EXPECT_EQ(ask(operator_client, "status"), "OK state=idle");
  EXPECT_EQ(cell_server.server->client_count(), 1u);
  EXPECT_EQ(disconnects.wait_for(1), std::vector<ClientId>{1});  // the deaf one, once
}

TEST(ConsoleSlowClients, AClientFloodingCommandsWithoutReadingRepliesIsDropped) {
  Disconnects disconnects;
  ServerUnderTest cell_server(small_queue(disconnects));
  auto flooder = greeted(cell_server.socket);
  auto operator_client = greeted(cell_server.socket);
  std::string burst;
  for (int i = 0; i < 2000; ++i) burst += "help\n";  // ~1 KB per reply, never read
  int bursts = 0;
  while (bursts < 100 && flooder.send_raw(burst)) ++bursts;  // stops once the server drops it
  EXPECT_LT(bursts, 100);
  ASSERT_TRUE(cell_server.log.wait_for("not reading its replies"));
  EXPECT_EQ(ask(operator_client, "status"), "OK state=idle");
  EXPECT_EQ(disconnects.wait_for(1), std::vector<ClientId>{1});  // the flooder, once
  EXPECT_EQ(cell_server.server->client_count(), 1u);
}

// The client vanishes with its reply written whole into its socket and none of it read. The
// kernel then resets the server's end (a Unix stream socket closed with unread data sets
// ECONNRESET on its peer), so the server's pending read fails: "read failed".
TEST(ConsoleSlowClients, AClientThatVanishesWithItsReplyUnreadIsResetAndForgotten) {
  Disconnects disconnects;
  ServerConfig config;
  disconnects.install(config);
  ServerUnderTest cell_server(std::move(config));
  {
    auto gone = greeted(cell_server.socket);
    ASSERT_TRUE(gone.send_line("status"));  // one short line: written in one piece
    ASSERT_TRUE(bytes_waiting(gone));       // the reply is there, unread
  }                                         // closed
  EXPECT_EQ(disconnects.wait_for(1), std::vector<ClientId>{1});
  EXPECT_TRUE(cell_server.log.wait_for("client 1 (unix"));
  EXPECT_TRUE(cell_server.log.contains(") read failed: Connection reset by peer"));
  EXPECT_FALSE(cell_server.log.contains(") disconnected"));
  auto next = greeted(cell_server.socket);
  EXPECT_EQ(ask(next, "status"), "OK state=idle");
  EXPECT_EQ(cell_server.server->client_count(), 1u);
  EXPECT_EQ(disconnects.wait_for(1).size(), 1u) << "closed once";
}

// The client reads its reply and goes: an orderly end of stream, "disconnected".
TEST(ConsoleSlowClients, AClientThatReadsItsReplyAndGoesIsDisconnectedAndForgotten) {
  Disconnects disconnects;
  ServerConfig config;
  disconnects.install(config);
  ServerUnderTest cell_server(std::move(config));
  {
    auto gone = greeted(cell_server.socket);
    EXPECT_EQ(ask(gone, "status"), "OK state=idle");
  }
  EXPECT_EQ(disconnects.wait_for(1), std::vector<ClientId>{1});
  EXPECT_TRUE(cell_server.log.wait_for("client 1 (unix"));
  EXPECT_TRUE(cell_server.log.contains(") disconnected"));
  EXPECT_FALSE(cell_server.log.contains("failed"));
  auto next = greeted(cell_server.socket);
  EXPECT_EQ(ask(next, "status"), "OK state=idle");
  EXPECT_EQ(cell_server.server->client_count(), 1u);
}

}  // namespace
}  // namespace rac::console::test
