#include "rt/cell/app/console_control.hpp"

#include <array>
#include <string_view>

#include "rt/cell/app/console_commands.hpp"
#include "rt/cell/controller/cell_controller.hpp"

namespace rac::cell {
namespace {

using console::CommandCall;
using console::ErrorCode;
using console::Reply;

constexpr std::array<std::string_view, 17> kReadOnly{
    "status",          "result",       "latency", "faults",    "get",        "kb show",
    "robotmode",       "safetystatus", "wrench",  "jobs show", "jobs queue", "control take",
    "control release", "control show", "stop",    "estop",     "acknowledge"};

bool read_only(std::string_view name) {
  for (const auto r : kReadOnly) {
    if (r == name) return true;
  }
  return false;
}

std::string who(console::ClientId holder, console::ClientId asking) {
  return "client " + std::to_string(holder) + (holder == asking ? " (you)" : "");
}

// Under s.mutex.
std::optional<Reply> refusal(const ConsoleSession& s, console::ClientId client) {
  if (!s.controller || *s.controller == client) return std::nullopt;
  return Reply::error(ErrorCode::kNotAllowed,
                      "read-only: client " + std::to_string(*s.controller) +
                          " holds control (it sends 'control release' or disconnects; then "
                          "'control take')");
}

Reply take(ConsoleSession& s, console::JobRunner& jobs, console::ClientId client) {
  {
    std::lock_guard lock(s.mutex);
    if (s.controller && *s.controller != client) {
      return Reply::error(ErrorCode::kNotAllowed,
                          "client " + std::to_string(*s.controller) +
                              " holds control; it must 'control release' or disconnect first");
    }
    s.controller = client;
  }
  jobs.publish("control", "taken by client " + std::to_string(client));
  return Reply::success("control taken: client " + std::to_string(client) +
                        "; the other clients are read-only");
}

Reply release(ConsoleSession& s, console::JobRunner& jobs, console::ClientId client) {
  {
    std::lock_guard lock(s.mutex);
    if (!s.controller) return Reply::error(ErrorCode::kNotAllowed, "nobody holds control");
    if (*s.controller != client) {
      return Reply::error(ErrorCode::kNotAllowed,
                          "you do not hold control; " + who(*s.controller, client) + " does");
    }
    s.controller.reset();
  }
  jobs.publish("control", "free: released by client " + std::to_string(client));
  return Reply::success("control released");
}

Reply acknowledge_estop(CellController& cell, console::JobRunner& jobs, ConsoleSession& s,
                        const CommandCall& call) {
  {
    std::lock_guard lock(s.mutex);
    if (!s.controller) {
      return Reply::error(ErrorCode::kNotAllowed,
                          "an e-stop is acknowledged only by the client holding control: send "
                          "'control take' first");
    }
    if (*s.controller != call.client) {
      return Reply::error(ErrorCode::kNotAllowed,
                          "read-only: client " + std::to_string(*s.controller) +
                              " holds control, and only it acknowledges the e-stop");
    }
  }
  if (!cell.safety().active(SafetyCause::kEmergencyStop)) {
    return Reply::error(ErrorCode::kNotAllowed, "no e-stop to acknowledge");
  }
  return console::start_job(
      jobs, "reset",
      [&cell](std::stop_token) {
        const auto r = cell.reset(true);
        std::string out = "acknowledged estop; cleared";
        for (auto c : r.cleared) out.append(" ").append(to_string(c));
        out.append("; still active");
        for (auto c : r.still_active) out.append(" ").append(to_string(c));
        if (!r.still_active.empty()) throw console::JobFailed(out);
        return out;
      },
      s.wait_for(call.client));
}

}  // namespace

void add_control_commands(console::CommandRegistry& reg, CellController& cell,
                          console::JobRunner& jobs, ConsoleSession& s) {
  reg.add_simple("control take", "become the controlling client; the others become read-only",
                 [&](const CommandCall& c) { return take(s, jobs, c.client); });
  reg.add_simple("control release", "give control up (any client may then take it)",
                 [&](const CommandCall& c) { return release(s, jobs, c.client); });
  reg.add_simple("control show", "who holds control: free, client N (you) or client N",
                 [&](const CommandCall& c) {
                   std::lock_guard lock(s.mutex);
                   return Reply::success(s.controller ? "control " + who(*s.controller, c.client)
                                                      : std::string("control free"));
                 });
  reg.add({"acknowledge",
           {console::choice("cause", {"estop"})},
           1,
           1,
           "clear the operator's e-stop (and any other cause that is gone): only the client "
           "holding control",
           [&](const CommandCall& c) { return acknowledge_estop(cell, jobs, s, c); }});
}

console::CommandSpec gate_by_control(const console::CommandSpec& spec, ConsoleSession& s) {
  console::CommandSpec gated = spec;
  if (read_only(spec.name)) return gated;
  gated.handler = [&s, handler = spec.handler](const CommandCall& call) {
    {
      std::lock_guard lock(s.mutex);
      if (auto refused = refusal(s, call.client)) return *refused;
    }
    return handler(call);
  };
  return gated;
}

void console_client_left(ConsoleSession& s, console::JobRunner& jobs, console::ClientId client) {
  bool held = false;
  {
    std::lock_guard lock(s.mutex);
    s.refuse_when_busy.erase(client);
    held = s.controller == client;
    if (held) s.controller.reset();
  }
  if (held) {
    jobs.publish("control", "free: client " + std::to_string(client) +
                                " disconnected; the cell stays as it is");
  }
}

}  // namespace rac::cell
