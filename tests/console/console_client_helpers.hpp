#pragma once
// Raw-socket helpers for the server tests: connect, read the banner, ask one line.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "io/console/client_connection.hpp"
#include "io/console/line_protocol.hpp"

namespace rac::console::test {

inline ClientConnection greeted(const std::filesystem::path& socket) {
  auto connection = ClientConnection::connect_unix(socket);
  const auto banner = connection.read_line();
  EXPECT_TRUE(banner.has_value());
  if (banner) {
    EXPECT_EQ(classify_server_line(*banner), ServerLineKind::kBanner) << *banner;
  }
  return connection;
}

/// Send raw bytes (no '\n' added) and return the next line, or "<closed>".
inline std::string ask_raw(ClientConnection& connection, std::string_view bytes) {
  EXPECT_TRUE(connection.send_raw(bytes));
  return connection.read_line().value_or("<closed>");
}

inline std::string ask(ClientConnection& connection, std::string_view line) {
  return ask_raw(connection, std::string(line) + "\n");
}

}  // namespace rac::console::test
