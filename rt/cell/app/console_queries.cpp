#include "rt/cell/app/console_queries.hpp"

#include <array>
#include <cstdio>

#include "rt/cell/controller/cell_controller.hpp"
#include "rt/cell/safety/safety_table.hpp"

namespace rac::cell {
namespace {

// The unit words carry no blank, so every field stays one key=value word.
const char* unit_word(const char* unit) noexcept {
  return std::string_view(unit) == "N m"     ? "N_m"
         : std::string_view(unit) == "lb in" ? "lb_in"
                                             : unit;
}

}  // namespace

std::string_view robot_mode(std::string_view running_job) noexcept {
  if (running_job.empty()) return "IDLE";
  if (running_job == "insert" || running_job == "campaign") return "RUNNING";
  return "BUSY";
}

std::string_view safety_status(std::uint32_t mask) noexcept {
  return to_string(safety_status_of(mask));  // each cause's word is its safety table row's
}

std::string format_wrench(const WrenchSample& s, DisplayUnits units) {
  std::array<double, 6> w{};
  for (std::size_t i = 0; i < 3; ++i) w[i] = force_in(units, s.w[i]);
  for (std::size_t i = 3; i < 6; ++i) w[i] = moment_in(units, s.w[i]);
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "fx=%.3f fy=%.3f fz=%.3f mx=%.3f my=%.3f mz=%.3f force_unit=%s moment_unit=%s "
                "flags=0x%x seq=%llu t=%.4f",
                w[0], w[1], w[2], w[3], w[4], w[5], unit_word(force_unit(units)),
                unit_word(moment_unit(units)), static_cast<unsigned>(s.flags),
                static_cast<unsigned long long>(s.seq), rt::to_seconds(s.t));
  // The flags in words last: describe_sample_flags() may hold blanks ("stale (count1 stopped)").
  return std::string(buf) + " flag_words=" + describe_sample_flags(s.flags);
}

void register_query_commands(console::CommandRegistry& reg, CellController& cell,
                             console::JobRunner& jobs, DisplayUnits units) {
  using console::CommandCall;
  using console::Reply;
  reg.add_simple("robotmode", "one word: IDLE, RUNNING (insert, campaign) or BUSY (other jobs)",
                 [&jobs](const CommandCall&) {
                   return Reply::success(std::string(robot_mode(jobs.running_topic())));
                 });
  reg.add_simple("safetystatus",
                 "one word: NORMAL, OPERATOR_STOP, PROTECTIVE_STOP, FAULT, VAL_EMERGENCY_STOP or "
                 "EMERGENCY_STOP (the most severe active cause)",
                 [&cell](const CommandCall&) {
                   return Reply::success(std::string(safety_status(cell.safety().active_mask())));
                 });
  reg.add({.name = "wrench",
           .args = {console::choice("units", {"lb", "si"})},
           .min_args = 0,
           .max_args = 1,
           .summary =
               "the present filtered wrench (fx fy fz, mx my mz) and the sampler's flags, in "
               "lb and lb in or, with si, N and N m",
           .handler = [&cell, units](const CommandCall& c) {
             const DisplayUnits u = c.args.empty() ? units : parse_units(c.args[0]);
             return Reply::success(format_wrench(cell.latest_wrench(), u));
           }});
}

}  // namespace rac::cell
