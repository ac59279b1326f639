#include "rt/cell/desk/desk_endpoint.hpp"

#include <arpa/inet.h>

#include <charconv>

namespace rac::cell::desk {

DeskEndpoint parse_desk_endpoint(std::string_view text) {
  DeskEndpoint e;
  const auto colon = text.rfind(':');
  std::string_view port = text;
  if (colon != std::string_view::npos) {
    e.address = std::string(text.substr(0, colon));
    port = text.substr(colon + 1);
    in_addr a{};
    if (::inet_pton(AF_INET, e.address.c_str(), &a) != 1) {
      throw DeskError("--desk " + std::string(text) + ": '" + e.address +
                      "' is not an IPv4 address (use e.g. 127.0.0.1:8080 or just 8080)");
    }
  }
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc{} || end != port.data() + port.size() || value > 65535) {
    throw DeskError("--desk " + std::string(text) + ": '" + std::string(port) +
                    "' is not a port number 0..65535");
  }
  e.port = static_cast<std::uint16_t>(value);
  return e;
}

bool is_loopback(const std::string& ipv4) noexcept {
  in_addr a{};
  if (::inet_pton(AF_INET, ipv4.c_str(), &a) != 1) return false;
  return (ntohl(a.s_addr) >> 24) == 127;
}

void check_token(const std::string& token) {
  if (!token.empty() && token.size() < kMinTokenLength) {
    throw DeskError("desk token: " + std::to_string(token.size()) + " characters; at least " +
                    std::to_string(kMinTokenLength) + " are needed");
  }
}

void check_bind_allowed(const DeskEndpoint& endpoint, const std::string& token) {
  check_token(token);
  if (is_loopback(endpoint.address) || !token.empty()) return;
  throw DeskError("--desk " + endpoint.address + ":" + std::to_string(endpoint.port) +
                  ": refusing to serve beyond this machine without a token (the page can "
                  "command the cell): give --desk-token TOKEN or [desk] token in rac.toml, or "
                  "bind 127.0.0.1");
}

}  // namespace rac::cell::desk
