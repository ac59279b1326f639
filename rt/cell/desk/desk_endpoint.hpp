#pragma once
// Where the desk listens, and who may command the cell through it.
//
// `--desk [ADDR:]PORT` (or [desk] listen in rac.toml): an IPv4 address and a port; a port
// alone means 127.0.0.1. Port 0 asks the kernel for a free one (the daemon prints the one it
// got). A bind beyond this machine (any address outside 127.0.0.0/8) needs the desk token:
// the page on another host could otherwise start insertions.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rac::cell::desk {

/// A desk option or request that cannot be accepted; the message names the value and why.
class DeskError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DeskEndpoint {
  std::string address = "127.0.0.1";
  std::uint16_t port = 0;
};

/// Parses "[ADDR:]PORT". @throw DeskError naming the text and what is wrong with it.
[[nodiscard]] DeskEndpoint parse_desk_endpoint(std::string_view text);
/// True for 127.0.0.0/8 (the addresses only this machine can reach).
[[nodiscard]] bool is_loopback(const std::string& ipv4) noexcept;
/// @throw DeskError when `endpoint` is beyond loopback and `token` is empty, saying how to fix it.
void check_bind_allowed(const DeskEndpoint& endpoint, const std::string& token);

/// The minimum token length (the console's TCP rule).
inline constexpr std::size_t kMinTokenLength = 16;
/// @throw DeskError when a token is given but shorter than kMinTokenLength.
void check_token(const std::string& token);

}  // namespace rac::cell::desk
