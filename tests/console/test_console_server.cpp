// The console server over a real Unix domain socket: banner, replies, every kind of bad line,
// built-ins, events and jobs.
#include <gtest/gtest.h>

#include <cstdint>

#include "io/console/console_error.hpp"
#include "io/console/console_server.hpp"
#include "tests/console/console_client_helpers.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console::test {
namespace {

class ConsoleServerTest : public ::testing::Test {
 protected:
  ServerUnderTest cell_server_;
  ClientConnection client_ = greeted(cell_server_.socket);
};

TEST_F(ConsoleServerTest, GreetsWithABannerNamingTheProtocol) {
  auto other = ClientConnection::connect_unix(cell_server_.socket);
  const auto banner = other.read_line();
  ASSERT_TRUE(banner);
  EXPECT_EQ(*banner, "RAC rac console protocol 1; one command per line, 'help' lists them");
}

TEST_F(ConsoleServerTest, AnswersEachCommandWithOneOkOrErrLine) {
  EXPECT_EQ(ask(client_, "status"), "OK state=idle");
  EXPECT_EQ(ask(client_, "place -0.8 -0.4 0"), "OK placed -0.8 -0.4 0");
  EXPECT_EQ(ask(client_, "frobnicate"),
            "ERR unknown-command 'frobnicate' is not a command; 'help' lists them");
  EXPECT_EQ(ask(client_, "learn sideways"),
            "ERR bad-arguments learn: argument 1 (on|off|start|stop) 'sideways' must be one of "
            "on|off|start|stop");
  EXPECT_EQ(ask(client_, "boom"), "ERR failed boom: sensor on fire");
  EXPECT_EQ(ask(client_, "multiline"), "OK one?two??three");
  EXPECT_EQ(cell_server_.cell.place_calls, 1);
}

TEST_F(ConsoleServerTest, AcceptsCrLfAndPipelinedLinesInOrder) {
  EXPECT_TRUE(client_.send_raw("status\r\necho a\necho \"b c\"\n"));
  EXPECT_EQ(client_.read_line(), "OK state=idle");
  EXPECT_EQ(client_.read_line(), "OK <a>");
  EXPECT_EQ(client_.read_line(), "OK <b c>");
}

TEST_F(ConsoleServerTest, IgnoresEmptyBlankAndCommentLines) {
  EXPECT_EQ(ask_raw(client_, "\n\r\n \t \n# a comment\nstatus\n"), "OK state=idle");
}

TEST_F(ConsoleServerTest, RefusesALineOverTheLimitOnceAndRecovers) {
  const std::string at_limit = "echo " + std::string(kMaxLineBytes - 5, 'x');
  EXPECT_EQ(ask(client_, at_limit), "OK <" + std::string(kMaxLineBytes - 5, 'x') + ">");
  EXPECT_EQ(ask(client_, at_limit + "y"), "ERR line-too-long line of 257 bytes; the limit is 256");
  EXPECT_EQ(ask(client_, "place " + std::string(100000, '1')),
            "ERR line-too-long line of 100006 bytes; the limit is 256");
  EXPECT_EQ(ask(client_, "status"), "OK state=idle");
  EXPECT_EQ(cell_server_.cell.place_calls, 0);
}

TEST_F(ConsoleServerTest, RefusesBinaryBytesNamingTheFirstOne) {
  EXPECT_EQ(ask_raw(client_, std::string("place 1 2 3\0\n", 13)),
            "ERR bad-bytes byte 0x00 at offset 11 is not printable ASCII");
  EXPECT_EQ(ask(client_, "status\x7f"),
            "ERR bad-bytes byte 0x7F at offset 6 is not printable ASCII");
  EXPECT_EQ(ask(client_, "echo caf\xc3\xa9"),
            "ERR bad-bytes byte 0xC3 at offset 8 is not printable ASCII");
  EXPECT_EQ(ask(client_, "\x1b[A"), "ERR bad-bytes byte 0x1B at offset 0 is not printable ASCII");
  EXPECT_EQ(cell_server_.cell.place_calls, 0);
}

TEST_F(ConsoleServerTest, AnswersEveryLineOfRandomGarbageWithErrAndChangesNothing) {
  std::uint32_t state = 12345;  // fixed seed: the same garbage every run
  std::string garbage;
  for (int i = 0; i < 20000; ++i) {
    state = state * 1664525u + 1013904223u;
    garbage.push_back(static_cast<char>(state >> 24));
  }
  garbage.push_back('\n');
  std::size_t expected_replies = 0;
  for (std::size_t start = 0, end; (end = garbage.find('\n', start)) != std::string::npos;
       start = end + 1) {
    if (expects_reply(std::string_view(garbage).substr(start, end - start))) ++expected_replies;
  }
  ASSERT_GT(expected_replies, 10u);
  ASSERT_TRUE(client_.send_raw(garbage));
  for (std::size_t i = 0; i < expected_replies; ++i) {
    const auto reply = client_.read_line();
    ASSERT_TRUE(reply);
    EXPECT_EQ(classify_server_line(*reply), ServerLineKind::kErr) << *reply;
  }
  EXPECT_EQ(ask(client_, "status"), "OK state=idle");
  EXPECT_EQ(cell_server_.cell.place_calls + cell_server_.cell.learn_calls, 0);
}

TEST_F(ConsoleServerTest, RefusesBadQuotingAndTooManyWords) {
  EXPECT_EQ(ask(client_, "kb load \"half"), "ERR bad-arguments unterminated \" quote");
  EXPECT_EQ(ask(client_, "echo 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16"),
            "ERR bad-arguments more than 16 words");
}

TEST_F(ConsoleServerTest, HelpListsEveryCommandWithItsUsage) {
  // A multi-line reply: "OK- " lines, then one final OK line (line_protocol.hpp).
  ASSERT_TRUE(client_.send_line("help"));
  const std::string help = client_.read_reply().value_or("<closed>");
  for (const char* usage :
       {"OK- status                            print the state", "OK- place <dx> <dy> <drz>  ",
        "OK- kb load <FILE>  ", "OK- kb show  ", "OK- learn <on|off|start|stop>  ",
        "OK- subscribe [<topic>...]  ", "OK- help [<command>]  ",
        "OK- quit                              close this connection"}) {
    EXPECT_NE(help.find(usage), std::string::npos) << usage << " in " << help;
  }
  EXPECT_NE(help.find("\nOK 17 commands; 'help <command>' shows one"), std::string::npos) << help;
  EXPECT_EQ(help.find("\nOK 17 commands"), help.rfind('\n')) << "the OK line ends the reply";
  ASSERT_TRUE(client_.send_line("help place"));
  EXPECT_EQ(client_.read_reply(),
            "OK- usage: place <dx> <dy> <drz>\nOK-   reposition the peg [mm, mm, deg]\n"
            "OK place <dx> <dy> <drz> -- reposition the peg [mm, mm, deg]");
  ASSERT_TRUE(client_.send_line("help kb"));
  EXPECT_EQ(client_.read_reply(),
            "OK- kb load <FILE>                    load the knowledge base\n"
            "OK- kb save <FILE>                    save the knowledge base\n"
            "OK- kb show                           summarise the knowledge base\n"
            "OK kb: 3 commands");
  EXPECT_EQ(ask(client_, "help nothing"),
            "ERR unknown-command 'nothing' is not a command; 'help' lists them");
  EXPECT_EQ(ask(client_, "status"), "OK state=idle");  // the next reply is framed as before
}

TEST_F(ConsoleServerTest, QuitSaysByeAndCloses) {
  EXPECT_EQ(ask(client_, "quit"), "OK bye");
  EXPECT_FALSE(client_.read_line());
  EXPECT_FALSE(client_.send_line("status"));  // the peer is gone: EPIPE
}

TEST_F(ConsoleServerTest, AuthOnTheUnixSocketIsNotNeeded) {
  EXPECT_EQ(ask(client_, "auth sometoken"), "ERR not-allowed already authenticated");
}

TEST_F(ConsoleServerTest, ServesSeveralClientsEachWithItsOwnReplies) {
  std::vector<ClientConnection> clients;
  clients.reserve(8);
  for (int i = 0; i < 8; ++i) clients.push_back(greeted(cell_server_.socket));
  for (int round = 0; round < 3; ++round) {
    for (std::size_t i = 0; i < clients.size(); ++i) {
      ASSERT_TRUE(
          clients[i].send_line("echo c" + std::to_string(i) + " r" + std::to_string(round)));
    }
    for (std::size_t i = clients.size(); i-- > 0;) {
      EXPECT_EQ(clients[i].read_line(),
                "OK <c" + std::to_string(i) + "><r" + std::to_string(round) + ">");
    }
  }
  EXPECT_EQ(cell_server_.server->client_count(), 9u);
}

TEST_F(ConsoleServerTest, EventsReachOnlySubscribedClients) {
  auto other = greeted(cell_server_.socket);
  EXPECT_EQ(ask(client_, "subscribe insert"), "OK subscribed to insert");
  EXPECT_EQ(ask(client_, "subscribe campaign"), "OK subscribed to campaign insert");
  cell_server_.server->publish_event("insert", "done ok depth=12.0");
  cell_server_.server->publish_event("bias", "moved 0.4 lb");
  EXPECT_EQ(client_.read_line(), "EVENT insert done ok depth=12.0");
  EXPECT_EQ(ask(other, "status"), "OK state=idle");    // the event did not go to `other`
  EXPECT_EQ(ask(client_, "status"), "OK state=idle");  // nor the bias event to `client_`
  EXPECT_EQ(ask(client_, "unsubscribe insert"), "OK subscribed to campaign");
  EXPECT_EQ(ask(other, "subscribe"), "OK subscribed to all events");
  cell_server_.server->publish_event("bias", "moved 0.5 lb");
  EXPECT_EQ(other.read_line(), "EVENT bias moved 0.5 lb");
}

TEST_F(ConsoleServerTest, LongCommandsStartAJobAndReportByEvent) {
  EXPECT_EQ(ask(client_, "subscribe slow"), "OK subscribed to slow");
  EXPECT_EQ(ask(client_, "slow"), "OK started slow");
  auto other = greeted(cell_server_.socket);
  EXPECT_EQ(ask(other, "slow"), "ERR busy slow is running");
  EXPECT_EQ(ask(other, "tick"), "ERR busy slow is running");
  EXPECT_EQ(ask(other, "status"), "OK state=idle");  // the server is not held up by the job
  cell_server_.cell.release_slow();
  EXPECT_EQ(client_.read_line(), "EVENT slow done finished");
  EXPECT_EQ(ask(client_, "tick"), "OK started tick");
}

TEST(ConsoleServerLimits, TellsTheClientOverTheLimitItIsBusy) {
  ServerConfig config;
  config.max_clients = 2;
  ServerUnderTest cell_server(config);
  auto first = greeted(cell_server.socket);
  auto second = greeted(cell_server.socket);
  auto third = ClientConnection::connect_unix(cell_server.socket);
  EXPECT_NE(third.read_line().value_or("").find("busy: too many local clients (2), only estop"),
            std::string::npos);
  EXPECT_EQ(ask(third, "status"),
            "ERR busy too many clients: this reserved connection takes only estop and quit");
  EXPECT_EQ(ask(third, "quit"), "OK bye");
  EXPECT_EQ(ask(first, "quit"), "OK bye");
  ASSERT_TRUE(cell_server.log.wait_for("client 1 (unix"));
  ASSERT_TRUE(cell_server.log.wait_for(") closed"));
  auto fourth = greeted(cell_server.socket);
  EXPECT_EQ(ask(fourth, "status"), "OK state=idle");
}

TEST(ConsoleServerLimits, LogsAHandlerThatOverrunsItsBudget) {
  ServerConfig config;
  config.handler_budget = -1;  // every handler overruns it
  ServerUnderTest cell_server(config);
  auto client = greeted(cell_server.socket);
  EXPECT_EQ(ask(client, "status"), "OK state=idle");
  EXPECT_TRUE(cell_server.log.wait_for("command 'status' from client 1 ran"));
  EXPECT_FALSE(cell_server.log.contains("command 'help'"));
}

TEST(ConsoleServerLimits, DoesNotLogHandlersWithinBudget) {
  ServerConfig config;
  config.handler_budget = 3600 * rt::kNanosPerSecond;  // no handler can overrun this
  ServerUnderTest cell_server(config);
  auto client = greeted(cell_server.socket);
  EXPECT_EQ(ask(client, "status"), "OK state=idle");
  EXPECT_EQ(ask(client, "quit"), "OK bye");
  ASSERT_TRUE(cell_server.log.wait_for(") closed"));
  EXPECT_FALSE(cell_server.log.contains("over the handler budget"));
}

TEST(ConsoleServerLimits, RefusesBadConfigValuesNamingThem) {
  ServerConfig config;
  config.max_clients = 0;
  EXPECT_THROW(ConsoleServer server(config, CommandRegistry{}), ConsoleError);
  config = ServerConfig{};
  config.max_output_bytes = 100;
  try {
    ConsoleServer server(config, CommandRegistry{});
    FAIL() << "accepted a tiny output queue";
  } catch (const ConsoleError& e) {
    EXPECT_NE(std::string(e.what()).find("max_output_bytes"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rac::console::test
