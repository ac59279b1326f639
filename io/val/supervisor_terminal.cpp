#include "io/val/supervisor_terminal.hpp"

#include <array>

#include "io/val/val_error.hpp"
#include "rt/core/process_liveness.hpp"

namespace rac::val {
namespace {

// Splits on '\n', dropping '\r'.
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char c : text) {
    if (c == '\r') continue;
    if (c == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

bool ends_with_prompt(const std::string& s) {
  return s == "." || (s.size() >= 2 && s.back() == '.' && s[s.size() - 2] == '\n');
}

}  // namespace

std::string SupervisorReply::text() const {
  std::string out;
  for (const auto& l : lines) {
    if (!out.empty()) out += '\n';
    out += l;
  }
  return out;
}

SupervisorTerminal::SupervisorTerminal(SerialLine line, rt::Nanos default_timeout)
    : line_(std::move(line)), default_timeout_(default_timeout) {}

void SupervisorTerminal::drain_unsolicited() noexcept {
  std::array<std::uint8_t, 256> buf{};
  while (line_.read_some(buf, 0).status == IoStatus::kOk) {
  }
}

SupervisorReply SupervisorTerminal::execute(std::string_view command, rt::Nanos timeout) {
  if (command.find_first_of("\r\n") != std::string_view::npos) {
    throw SupervisorError("supervisor: command contains CR or LF: '" + std::string(command) + "'");
  }
  if (timeout <= 0) timeout = default_timeout_;
  drain_unsolicited();
  std::string out(command);
  out += '\r';
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(out.data());
  const IoResult w = line_.write_all({bytes, out.size()}, timeout);
  if (w.status != IoStatus::kOk) {
    throw_if_peer_gone(command, w.status == IoStatus::kClosed);
    throw SupervisorError("supervisor " + line_.name() + ": cannot send '" + std::string(command) +
                          "': line " + (w.status == IoStatus::kClosed ? "broken" : "write failed"));
  }
  std::string received;
  const rt::Nanos sent = rt::real_clock().now();
  rt::Nanos deadline = sent + timeout;
  bool told = false;
  std::array<std::uint8_t, 256> buf{};
  while (!ends_with_prompt(received)) {
    const rt::Nanos left = deadline - rt::real_clock().now();
    const IoResult r = left > 0 ? line_.read_some(buf, left) : IoResult{IoStatus::kTimeout, 0, 0};
    if (r.status == IoStatus::kOk) {
      received.append(reinterpret_cast<const char*>(buf.data()), r.bytes);
    } else if (r.status == IoStatus::kTimeout &&
               keep_waiting(command, rt::real_clock().now() - sent, told)) {
      told = true;
      deadline = rt::real_clock().now() + timeout;  // ask the process again after as long
    } else if (r.status == IoStatus::kTimeout) {
      throw SupervisorError("supervisor " + line_.name() + ": no prompt within " +
                            std::to_string(rt::to_millis(timeout)) + " ms after '" +
                            std::string(command) + "' (received: '" + received + "')");
    } else {
      throw_if_peer_gone(command, true);
      throw SupervisorError("supervisor " + line_.name() +
                            ": line broken while waiting for the reply to '" +
                            std::string(command) + "'");
    }
  }
  received.pop_back();  // the prompt
  SupervisorReply reply;
  std::vector<std::string> lines = split_lines(received);
  std::size_t first = 0;
  if (!lines.empty() && lines[0] == command) first = 1;  // the echo
  for (std::size_t i = first; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    if (reply.ok && lines[i].front() == '*') {
      reply.ok = false;
      reply.error = lines[i];
    }
    reply.lines.push_back(lines[i]);
  }
  return reply;
}

bool SupervisorTerminal::keep_waiting(std::string_view command, rt::Nanos waited, bool told) {
  if (peer_.pid <= 0) return false;
  throw_if_peer_gone(command, false);
  if (!peer_.wait_while_alive) return false;
  if (!told && peer_.on_wait) {
    peer_.on_wait("supervisor " + line_.name() + ": no reply to '" + std::string(command) +
                  "' within " + std::to_string(waited / rt::kNanosPerMilli) + " ms; " + peer_.name +
                  " is alive: waiting for it (the simulated clock does not time out a live peer)");
  }
  return true;
}

void SupervisorTerminal::throw_if_peer_gone(std::string_view command, bool line_broke) const {
  if (peer_.pid <= 0) return;
  // A closed line is the first sign of a dying process: its files close before it ends.
  constexpr rt::Nanos kDying = rt::kNanosPerSecond;
  const rt::ProcessFate fate =
      line_broke ? rt::await_process_end(peer_.pid, kDying) : rt::process_fate(peer_.pid);
  if (fate.alive) return;
  throw PeerGoneError("supervisor " + line_.name() + ": " + peer_.name + " " + fate.how +
                      " while the host waited for the reply to '" + std::string(command) + "'");
}

}  // namespace rac::val
