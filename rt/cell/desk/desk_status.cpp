#include "rt/cell/desk/desk_status.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rt/cell/console/console_status_text.hpp"
#include "rt/cell/safety/safety_table.hpp"

namespace rac::cell::desk {
namespace {

using nlohmann::json;

std::string with_value(const char* format, double value) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

json summary_json(const rt::LatencySummary& s) {
  return {{"count", s.count},     {"min_us", s.min_us}, {"p50_us", s.p50_us},  {"p99_us", s.p99_us},
          {"p999_us", s.p999_us}, {"max_us", s.max_us}, {"mean_us", s.mean_us}};
}

// "clock=sim profile=original kb=12 ..." → {"clock":"sim", ...}
json status_fields(const std::string& line) {
  json out = json::object();
  std::istringstream in(line);
  std::string word;
  while (in >> word) {
    const auto eq = word.find('=');
    if (eq != std::string::npos && eq > 0) out[word.substr(0, eq)] = word.substr(eq + 1);
  }
  return out;
}

}  // namespace

std::string cause_in_words(const SafetyEvent& e) {
  if (e.cause >= SafetyCause::kCount) return "unknown cause";
  const std::string words(row(e.cause).words);  // the safety table's words for the operator
  return words.find('%') == std::string::npos ? words : with_value(words.c_str(), e.value);
}

std::string status_message(CellController& cell) {
  json causes = json::array();
  for (const auto& e : cell.safety().snapshot()) {
    if (!e.active) continue;
    causes.push_back({{"cause", to_string(e.cause)},
                      {"words", cause_in_words(e)},
                      {"t", rt::to_seconds(e.first_time)},
                      {"value", e.value}});
  }
  AlterScheduler& a = cell.alter();
  const json link = {{"cycles", a.cycles_answered()},
                     {"late", a.monitor().missed()},
                     {"repeated", a.repeated()},
                     {"near_misses", a.monitor().near_misses()},
                     {"aborts", a.aborted()},
                     {"host_budget_ms", rt::to_millis(a.host_budget())},
                     {"turnaround", summary_json(a.monitor().used().summary())}};
  const json message = {
      {"type", "status"},
      {"safety", {{"motion_allowed", cell.safety().motion_allowed()}, {"causes", causes}}},
      {"link", link},
      {"cell", status_fields(status_line(cell))}};
  return message.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace rac::cell::desk
