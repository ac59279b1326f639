#include "rt/cell/controller/supervisor_contact_probe.hpp"

namespace rac::cell {

std::string truth_state(const std::string& line) {
  const auto at = line.find(" state=");
  if (at == std::string::npos) return "";
  const auto begin = at + 7;
  return line.substr(begin, line.find(' ', begin) - begin);
}

std::string SupervisorContactProbe::contact_state() {
  const val::SupervisorReply reply = ask_("TRUTH");
  if (!reply.ok) return "unknown";
  for (const auto& line : reply.lines) {
    if (auto state = truth_state(line); !state.empty()) return state;
  }
  return "unknown";
}

}  // namespace rac::cell
