// Issue 14 item 1: idle or unauthenticated clients must never lock the operator out. Stop and
// e-stop get through on a reserved path whatever fills the slots; idle and unauthenticated
// clients time out; each kind of client (local, TCP, TCP before auth) has its own limit.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/console/console_error.hpp"
#include "io/console/console_server.hpp"
#include "tests/console/console_client_helpers.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console::test {
namespace {

bool contains(const std::optional<std::string>& line, std::string_view needle) {
  return line && line->find(needle) != std::string::npos;
}

TEST(ConsoleReservedPath, EStopGetsThroughWhenIdleClientsHoldEverySlot) {
  ServerConfig config;
  config.max_clients = 3;
  ServerUnderTest cell_server(config);
  std::vector<ClientConnection> idle;
  for (int i = 0; i < 3; ++i) idle.push_back(greeted(cell_server.socket));
  auto operator_client = ClientConnection::connect_unix(cell_server.socket);
  const auto banner = operator_client.read_line();
  ASSERT_TRUE(contains(banner, "RAC ")) << banner.value_or("(closed)");
  EXPECT_TRUE(contains(banner, "busy: too many local clients (3), only estop and quit")) << *banner;
  EXPECT_EQ(ask(operator_client, "estop"), "OK safe state");
  EXPECT_EQ(cell_server.cell.estop_calls.load(), 1);
  EXPECT_EQ(ask(operator_client, "place 1 2 3"),
            "ERR busy too many clients: this reserved connection takes only estop and quit");
  EXPECT_EQ(cell_server.cell.place_calls.load(), 0);  // nothing but the e-stop ran
}

TEST(ConsoleReservedPath, SilentReservedConnectionsMakeRoomForANewOne) {
  ServerConfig config;
  config.max_clients = 1;
  config.max_emergency = 2;
  ServerUnderTest cell_server(config);
  auto served = greeted(cell_server.socket);
  auto silent_a = greeted(cell_server.socket);  // reserved path, sends nothing
  auto silent_b = greeted(cell_server.socket);
  auto operator_client = greeted(cell_server.socket);  // evicts silent_a
  EXPECT_EQ(ask(operator_client, "estop"), "OK safe state");
  EXPECT_TRUE(contains(silent_a.read_line(), "ERR busy closed to make room on the reserved path"));
  EXPECT_FALSE(silent_a.read_line());
}

TEST(ConsoleReservedPath, ReservedConnectionsThatAllSpokeAreNotEvicted) {
  ServerConfig config;
  config.max_clients = 1;
  config.max_emergency = 1;
  ServerUnderTest cell_server(config);
  auto served = greeted(cell_server.socket);
  auto reserved = greeted(cell_server.socket);
  EXPECT_EQ(ask(reserved, "estop"), "OK safe state");
  auto refused = ClientConnection::connect_unix(cell_server.socket);
  EXPECT_TRUE(contains(refused.read_line(), "ERR busy too many local clients (1) and every"));
  EXPECT_EQ(ask(reserved, "estop"), "OK safe state");  // still open
}

TEST(ConsoleReservedPath, AReservedConnectionIsClosedAfterItsTimeout) {
  ServerConfig config;
  config.max_clients = 1;
  config.emergency_timeout = 50 * rt::kNanosPerMilli;
  ServerUnderTest cell_server(config);
  auto served = greeted(cell_server.socket);
  auto reserved = greeted(cell_server.socket);
  EXPECT_TRUE(contains(reserved.read_line(), "ERR busy reserved connection closed after 50 ms"));
  EXPECT_FALSE(reserved.read_line());
}

TEST(ConsoleReservedPath, AnIdleClientTimesOutAndFreesItsSlot) {
  ServerConfig config;
  config.max_clients = 1;
  config.idle_timeout = 100 * rt::kNanosPerMilli;
  ServerUnderTest cell_server(config);
  auto idle = greeted(cell_server.socket);
  const auto goodbye = idle.read_line();  // blocks until the server gives up on it
  EXPECT_TRUE(contains(goodbye, "ERR not-allowed idle for ")) << goodbye.value_or("(closed)");
  EXPECT_FALSE(idle.read_line());
  ASSERT_TRUE(cell_server.log.wait_for("(limit 100 ms); closed"));
  ASSERT_TRUE(cell_server.log.wait_for(") closed"));
  auto next = greeted(cell_server.socket);
  EXPECT_EQ(ask(next, "status"), "OK state=idle");  // served, not the reserved path
}

TEST(ConsoleReservedPath, ASubscriberWaitingForEventsIsNotIdle) {
  ServerConfig config;
  config.idle_timeout = 50 * rt::kNanosPerMilli;
  ServerUnderTest cell_server(config);
  auto listener = greeted(cell_server.socket);
  EXPECT_EQ(ask(listener, "subscribe insert"), "OK subscribed to insert");
  auto idle = greeted(cell_server.socket);
  EXPECT_TRUE(contains(idle.read_line(), "ERR not-allowed idle"));  // 50 ms passed for both
  cell_server.server->publish_event("insert", "done");
  EXPECT_EQ(listener.read_line(), "EVENT insert done");
}

TEST(ConsoleReservedPath, UnauthenticatedTcpConnectionsDoNotTakeLocalSlots) {
  ServerConfig config;
  config.max_clients = 2;
  config.tcp = TcpListenerConfig{"127.0.0.1", 0, kToken};
  config.tcp->max_unauthenticated = 2;
  ServerUnderTest cell_server(config);
  const auto port = cell_server.server->tcp_port();
  std::vector<ClientConnection> strangers;
  for (int i = 0; i < 2; ++i) {
    strangers.push_back(ClientConnection::connect_tcp("127.0.0.1", port));
    EXPECT_TRUE(contains(strangers.back().read_line(), "auth required"));
  }
  auto third = ClientConnection::connect_tcp("127.0.0.1", port);
  EXPECT_TRUE(contains(third.read_line(), "ERR busy too many connections waiting to authenticate"));
  auto local_a = greeted(cell_server.socket);
  auto local_b = greeted(cell_server.socket);
  EXPECT_EQ(ask(local_a, "status"), "OK state=idle");
  EXPECT_EQ(ask(local_b, "status"), "OK state=idle");  // both served, not reserved
}

TEST(ConsoleReservedPath, AuthenticatedTcpClientsHaveTheirOwnLimitAndTheReservedPath) {
  ServerConfig config;
  config.max_clients = 1;
  config.tcp = TcpListenerConfig{"127.0.0.1", 0, kToken};
  config.tcp->max_clients = 1;
  ServerUnderTest cell_server(config);
  const auto port = cell_server.server->tcp_port();
  auto local = greeted(cell_server.socket);
  auto remote = ClientConnection::connect_tcp("127.0.0.1", port);
  EXPECT_TRUE(remote.read_line());
  EXPECT_EQ(ask(remote, std::string("auth ") + kToken), "OK authenticated");
  EXPECT_EQ(ask(remote, "status"), "OK state=idle");
  auto second_remote = ClientConnection::connect_tcp("127.0.0.1", port);
  EXPECT_TRUE(second_remote.read_line());
  EXPECT_TRUE(contains(ask(second_remote, std::string("auth ") + kToken),
                       "OK authenticated; busy: too many tcp clients (1), only estop and quit"));
  EXPECT_EQ(ask(second_remote, "estop"), "OK safe state");
}

TEST(ConsoleReservedPath, RefusesAZeroTimeoutNamingIt) {
  ServerConfig config;
  config.idle_timeout = 0;
  try {
    ConsoleServer server(config, CommandRegistry{});
    FAIL() << "accepted idle_timeout 0";
  } catch (const ConsoleError& e) {
    EXPECT_NE(std::string(e.what()).find("idle_timeout"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rac::console::test
