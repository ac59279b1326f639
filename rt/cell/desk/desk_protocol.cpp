#include "rt/cell/desk/desk_protocol.hpp"

#include <nlohmann/json.hpp>

#include "rt/cell/desk/desk_endpoint.hpp"

namespace rac::cell::desk {
namespace {

using nlohmann::json;

enum class Access { kAlways, kToken, kNever };

Access access_for(std::string_view name) {
  if (name == "stop" || name == "estop") return Access::kAlways;
  if (name == "insert" || name == "campaign" || name == "reset") return Access::kToken;
  return Access::kNever;
}

// Compares without stopping at the first difference (the time taken says nothing about where).
bool same_token(std::string_view a, std::string_view b) {
  unsigned diff = a.size() == b.size() ? 0u : 1u;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff |= static_cast<unsigned>(a[i] ^ (i < b.size() ? b[i] : 0));
  }
  return diff == 0;
}

}  // namespace

DeskCommand parse_desk_command(std::string_view frame) {
  const json j = json::parse(frame, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw DeskError("command frame is not a JSON object");
  DeskCommand c;
  const auto cmd = j.find("cmd");
  if (cmd == j.end() || !cmd->is_string() || cmd->get<std::string>().empty()) {
    throw DeskError("command frame: \"cmd\" (a command name) is missing");
  }
  c.words.push_back(cmd->get<std::string>());
  if (const auto args = j.find("args"); args != j.end()) {
    if (!args->is_array()) throw DeskError("command frame: \"args\" must be an array of strings");
    for (const auto& a : *args) {
      if (!a.is_string()) throw DeskError("command frame: \"args\" must be an array of strings");
      c.words.push_back(a.get<std::string>());
    }
  }
  if (const auto token = j.find("token"); token != j.end()) {
    if (!token->is_string()) throw DeskError("command frame: \"token\" must be a string");
    c.token = token->get<std::string>();
  }
  return c;
}

std::optional<std::string> refuse_desk_command(const DeskCommand& command,
                                               const std::string& desk_token) {
  const std::string& name = command.words.at(0);
  switch (access_for(name)) {
    case Access::kAlways:
      return std::nullopt;
    case Access::kNever:
      return "'" + name +
             "' is not available from the desk (stop, estop; insert, campaign, "
             "reset with the token); use rac-console";
    case Access::kToken:
      if (desk_token.empty()) {
        return "'" + name +
               "' needs the desk token, and this daemon has none (start it with "
               "--desk-token or set [desk] token)";
      }
      if (!same_token(command.token, desk_token)) return "'" + name + "': wrong or missing token";
      return std::nullopt;
  }
  return "unknown access rule";
}

std::string reply_message(std::string_view cmd, bool ok, std::string_view text) {
  return json{{"type", "reply"}, {"cmd", cmd}, {"ok", ok}, {"text", text}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string wrench_message(std::span<const WrenchBucket> buckets) {
  json t = json::array(), lo = json::array(), hi = json::array(), flags = json::array();
  for (const auto& b : buckets) {
    t.push_back(rt::to_seconds(b.t));
    lo.push_back(b.lo);
    hi.push_back(b.hi);
    flags.push_back(b.flags);
  }
  return json{{"type", "wrench"}, {"t", t}, {"lo", lo}, {"hi", hi}, {"flags", flags}}.dump();
}

std::string hello_message(const DeskLimits& l) {
  return json{{"type", "hello"},
              {"force_limit_lb", l.force_lb},
              {"moment_limit_lbin", l.moment_lbin},
              {"bucket_ms", l.bucket_ms},
              {"window_s", l.window_s},
              {"token_set", l.token_set}}
      .dump();
}

}  // namespace rac::cell::desk
