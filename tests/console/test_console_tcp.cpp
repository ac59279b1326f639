// The optional TCP listener: loopback only, and a token before anything else.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include "io/console/console_error.hpp"
#include "io/console/console_server.hpp"
#include "tests/console/console_client_helpers.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console::test {
namespace {

ServerConfig with_tcp(std::string address = "127.0.0.1", std::string token = kToken) {
  ServerConfig config;
  config.tcp = TcpListenerConfig{std::move(address), 0, std::move(token)};
  return config;
}

ClientConnection tcp_greeted(std::uint16_t port) {
  auto connection = ClientConnection::connect_tcp("127.0.0.1", port);
  const auto banner = connection.read_line();
  EXPECT_TRUE(banner);
  EXPECT_NE(banner.value_or("").find("auth required"), std::string::npos) << banner.value_or("");
  return connection;
}

std::string config_error(const ServerConfig& config) {
  try {
    ConsoleServer server(config, CommandRegistry{});
  } catch (const ConsoleError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ConsoleTcp, IsOffByDefault) {
  ServerUnderTest cell_server;
  EXPECT_EQ(cell_server.server->tcp_port(), 0u);
}

TEST(ConsoleTcp, ServesAClientThatSendsTheToken) {
  ServerUnderTest cell_server(with_tcp());
  ASSERT_NE(cell_server.server->tcp_port(), 0u);
  auto client = tcp_greeted(cell_server.server->tcp_port());
  EXPECT_EQ(ask(client, std::string("auth ") + kToken), "OK authenticated");
  EXPECT_EQ(ask(client, "status"), "OK state=idle");
  EXPECT_EQ(ask(client, "auth again"), "ERR not-allowed already authenticated");
}

TEST(ConsoleTcp, RefusesAWrongTokenAndCloses) {
  ServerUnderTest cell_server(with_tcp());
  auto client = tcp_greeted(cell_server.server->tcp_port());
  EXPECT_EQ(ask(client, "auth s3cret-token-0123456780"), "ERR unauthorised wrong token");
  EXPECT_FALSE(client.read_line());
  EXPECT_TRUE(cell_server.log.wait_for("refused: wrong token"));
}

TEST(ConsoleTcp, RefusesAnyCommandBeforeAuthAndRunsNothing) {
  ServerUnderTest cell_server(with_tcp());
  auto client = tcp_greeted(cell_server.server->tcp_port());
  EXPECT_EQ(ask(client, "place 1 2 3"), "ERR unauthorised send 'auth <token>' first");
  EXPECT_FALSE(client.read_line());
  EXPECT_EQ(cell_server.cell.place_calls, 0);
}

TEST(ConsoleTcp, ABadLineBeforeAuthEndsTheConnection) {
  ServerUnderTest cell_server(with_tcp());
  auto client = tcp_greeted(cell_server.server->tcp_port());
  EXPECT_EQ(ask(client, "\x01\x02"), "ERR bad-bytes byte 0x01 at offset 0 is not printable ASCII");
  EXPECT_FALSE(client.read_line());
}

TEST(ConsoleTcp, ClosesAClientThatNeverAuthenticates) {
  ServerConfig config = with_tcp();
  config.tcp->auth_timeout = 20 * rt::kNanosPerMilli;
  config.max_clients = 1;
  ServerUnderTest cell_server(config);
  auto silent = tcp_greeted(cell_server.server->tcp_port());
  EXPECT_EQ(silent.read_line(), "ERR unauthorised no 'auth <token>' line in time");
  EXPECT_FALSE(silent.read_line());
  EXPECT_TRUE(cell_server.log.wait_for("refused: no auth line in time"));
  auto next = greeted(cell_server.socket);  // its slot is free again
  EXPECT_EQ(ask(next, "status"), "OK state=idle");
}

TEST(ConsoleTcp, RefusesNonLoopbackAddressesAndWeakTokens) {
  EXPECT_NE(config_error(with_tcp("0.0.0.0")).find("not a loopback address"), std::string::npos);
  EXPECT_NE(config_error(with_tcp("192.168.1.10")).find("not a loopback address"),
            std::string::npos);
  EXPECT_NE(config_error(with_tcp("::")).find("not a loopback address"), std::string::npos);
  EXPECT_NE(config_error(with_tcp("localhost")).find("not an IP address"), std::string::npos);
  EXPECT_NE(config_error(with_tcp("127.0.0.1", "short")).find("at least 16"), std::string::npos);
  EXPECT_NE(config_error(with_tcp("127.0.0.1", "with a blank inside it")).find("without blanks"),
            std::string::npos);
  ServerConfig no_timeout = with_tcp();
  no_timeout.tcp->auth_timeout = 0;
  EXPECT_NE(config_error(no_timeout).find("auth_timeout"), std::string::npos);
}

// Every IPv4 address of this host that is not loopback must refuse the console port.
TEST(ConsoleTcp, IsNotReachableOnTheHostsOtherAddresses) {
  ServerUnderTest cell_server(with_tcp());
  const std::uint16_t port = cell_server.server->tcp_port();
  ifaddrs* list = nullptr;
  ASSERT_EQ(::getifaddrs(&list), 0);
  int tried = 0;
  for (const ifaddrs* entry = list; entry != nullptr; entry = entry->ifa_next) {
    if (entry->ifa_addr == nullptr || entry->ifa_addr->sa_family != AF_INET) continue;
    const auto* in = reinterpret_cast<const sockaddr_in*>(entry->ifa_addr);
    std::array<char, INET_ADDRSTRLEN> text{};
    ::inet_ntop(AF_INET, &in->sin_addr, text.data(), text.size());
    if (std::string(text.data()).rfind("127.", 0) == 0) continue;
    ++tried;
    EXPECT_THROW(ClientConnection::connect_tcp(text.data(), port), ConsoleError) << text.data();
  }
  ::freeifaddrs(list);
  auto client = tcp_greeted(port);  // while loopback serves
  EXPECT_EQ(ask(client, std::string("auth ") + kToken), "OK authenticated");
  if (tried == 0) GTEST_SKIP() << "this host has no non-loopback IPv4 address to try";
}

}  // namespace
}  // namespace rac::console::test
