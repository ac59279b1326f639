#pragma once
// What travels on the desk's WebSocket (JSON text frames), apart from the server's plumbing:
//
//  server → page: {"type":"hello"|"wrench"|"status"|"event"|"step"|"kb"|"row"|"reply", ...}
//  page → server: {"cmd":"stop"} | {"cmd":"campaign","args":["circular-chamfered","2"],
//                                    "token":"..."}
//
// Commands from the page run through the console's command registry (the same rules as
// rac-console); the desk only decides who may send which: stop and estop always (the operator
// must always be able to halt the cell), insert, campaign and reset only with the desk token,
// anything else never (the page is a view, not a second console).
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rt/cell/desk/desk_feed.hpp"

namespace rac::cell::desk {

struct DeskCommand {
  std::vector<std::string>
      words;  // the command's name then its arguments, as the registry takes them
  std::string token;
};

/// Parses a page's command frame. @throw DeskError naming what is wrong ("not JSON", "cmd
/// missing", "args must be an array of strings", ...).
[[nodiscard]] DeskCommand parse_desk_command(std::string_view frame);

/// nullopt when `command` may run, else the refusal in words. `desk_token` is the daemon's
/// ("" = none given: token commands are refused).
[[nodiscard]] std::optional<std::string> refuse_desk_command(const DeskCommand& command,
                                                             const std::string& desk_token);

/// {"type":"reply","cmd":..,"ok":..,"text":..}
[[nodiscard]] std::string reply_message(std::string_view cmd, bool ok, std::string_view text);
/// {"type":"wrench","t":[s..],"lo":[[7]..],"hi":[[7]..],"flags":[..]} for `buckets`.
[[nodiscard]] std::string wrench_message(std::span<const WrenchBucket> buckets);

/// What the page needs to know first.
struct DeskLimits {
  double force_lb = 15;
  double moment_lbin = 15;
  double bucket_ms = 10;
  double window_s = 10;
  bool token_set = false;
};
[[nodiscard]] std::string hello_message(const DeskLimits& limits);

}  // namespace rac::cell::desk
