// A client that stops reading must never hold up the server or the other clients: its output
// queue is bounded and it is disconnected, with a log line, when the queue would overflow.
#include <gtest/gtest.h>

#include "tests/console/console_client_helpers.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console::test {
namespace {

ServerConfig small_queue() {
  ServerConfig config;
  config.max_output_bytes = 2 * kMaxReplyBytes;  // the minimum, so the test overflows it fast
  return config;
}

TEST(ConsoleSlowClients, ASubscriberThatNeverReadsIsDroppedAndOthersAreServed) {
  ServerUnderTest cell_server(small_queue());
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
}

TEST(ConsoleSlowClients, AClientFloodingCommandsWithoutReadingRepliesIsDropped) {
  ServerUnderTest cell_server(small_queue());
  auto flooder = greeted(cell_server.socket);
  auto operator_client = greeted(cell_server.socket);
  std::string burst;
  for (int i = 0; i < 2000; ++i) burst += "help\n";  // ~1 KB per reply, never read
  int bursts = 0;
  while (bursts < 100 && flooder.send_raw(burst)) ++bursts;  // stops once the server drops it
  EXPECT_LT(bursts, 100);
  ASSERT_TRUE(cell_server.log.wait_for("not reading its replies"));
  EXPECT_EQ(ask(operator_client, "status"), "OK state=idle");
}

TEST(ConsoleSlowClients, AClientThatVanishesMidReplyIsForgotten) {
  ServerUnderTest cell_server;
  {
    auto gone = greeted(cell_server.socket);
    ASSERT_TRUE(gone.send_line("help"));
  }                                                         // closed before reading the reply
  ASSERT_TRUE(cell_server.log.wait_for("client 1 (unix"));  // its close line
  EXPECT_TRUE(cell_server.log.contains("disconnected") || cell_server.log.contains("failed"));
  auto next = greeted(cell_server.socket);
  EXPECT_EQ(ask(next, "status"), "OK state=idle");
  EXPECT_EQ(cell_server.server->client_count(), 1u);
}

}  // namespace
}  // namespace rac::console::test
