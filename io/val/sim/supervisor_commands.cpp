// The simulated VAL II monitor: the supervisor commands ValSimulator understands.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>

#include "io/val/sim/val_simulator.hpp"
#include "io/val/val_error.hpp"

namespace rac::val {
namespace {

std::string upper(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return std::toupper(c); });
  return out;
}
std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return out;
}
std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}
bool parse_int(std::string_view s, long long& out) {
  s = trim(s);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc{} && p == s.data() + s.size();
}

struct Program {
  std::string_view name;
  AlterMode mode;
};
constexpr Program kPrograms[] = {
    {"ALTER", {AlterFrame::kWorld, Accumulation::kCumulative}},
    {"ALTER.TOOL", {AlterFrame::kTool, Accumulation::kCumulative}},
    {"ALTER.NC", {AlterFrame::kWorld, Accumulation::kNonCumulative}},
    {"ALTER.TOOL.NC", {AlterFrame::kTool, Accumulation::kNonCumulative}},
};

}  // namespace

std::vector<std::string> ValSimulator::execute(std::string_view line) {
  line = trim(line);
  if (line.empty()) return {};
  const auto space = line.find_first_of(" \t");
  const std::string verb = upper(line.substr(0, space));
  const std::string_view args =
      space == std::string_view::npos ? std::string_view{} : trim(line.substr(space));
  if (hook_) {
    if (auto r = hook_(verb, args)) return *r;
  }
  return run_command(verb, args);
}

std::vector<std::string> ValSimulator::run_command(std::string_view verb, std::string_view args) {
  if (verb == "SPEED") {
    long long s = 0;
    if (!parse_int(args, s) || s < 1 || s > 100) return {"*Invalid argument* SPEED takes 1..100"};
    speed_ = static_cast<int>(s);
    return {};
  }
  if (verb == "EXECUTE" || verb == "EX") return execute_program(args);
  if (verb == "ABORT") return abort_program();
  // The program's own NOALTER: ends the ALTER session normally (VAL sends NOALTER, no abort).
  if (verb == "NOALTER") {
    if (!active_) return {"*No program executing*"};
    (void)end_session(std::nullopt);
    return {"ALTER ended"};
  }
  if (verb == "CALIBRATE") {
    if (active_) return {"*Program already executing*"};
    calibrated_ = true;
    return {"Robot calibrated"};
  }
  if (verb == "WHERE") {
    const Pose p = arm_->pose();
    char buf[128];
    std::snprintf(buf, sizeof buf, "%10.2f%10.2f%10.2f%10.2f%10.2f%10.2f", p.x, p.y, p.z, p.rx,
                  p.ry, p.rz);
    return {"     X[mm]     Y[mm]     Z[mm]   RX[deg]   RY[deg]   RZ[deg]", buf};
  }
  if (verb == "STATUS") {
    return {active_ ? "Program " + program_ + " executing" : std::string("Monitor idle"),
            "Speed " + std::to_string(speed_) + (calibrated_ ? ", calibrated" : ", not calibrated"),
            status_line()};
  }
  if (verb == "FAULT") {
    if (upper(args) == "CLEAR") {
      faults_.clear();
      return {"Faults cleared"};
    }
    try {
      const Fault f = parse_fault(lower(args), cycle_);
      faults_.add(f);
      return {"Fault planned: " + to_string(f)};
    } catch (const ConfigError& e) {
      return {std::string("*Invalid argument* ") + e.what()};
    }
  }
  if (verb == "QUIT") {
    quit_ = true;
    if (active_) (void)abort_program();
    return {"Simulator stopping"};
  }
  return {"*Unknown command* " + std::string(verb)};
}

std::vector<std::string> ValSimulator::execute_program(std::string_view args) {
  std::string_view name = args;
  long long cycles = 0;
  if (const auto comma = args.find(','); comma != std::string_view::npos) {
    name = trim(args.substr(0, comma));
    if (!parse_int(args.substr(comma + 1), cycles) || cycles < 1) {
      return {"*Invalid argument* cycle count must be a positive integer"};
    }
  }
  const std::string prog = upper(trim(name));
  const Program* found = nullptr;
  for (const auto& p : kPrograms) {
    if (p.name == prog) found = &p;
  }
  if (found == nullptr) return {"*Undefined program* " + prog};
  if (active_) return {"*Program already executing*"};
  if (!calibrated_) return {"*Robot not calibrated*"};
  if (!alter_.is_open()) return {"*ALTER line not connected*", "Program " + prog + " stopped"};
  if (!handshake(found->mode)) return {"*ALTER not acknowledged*", "Program " + prog + " stopped"};
  active_ = true;
  mode_alter_ = found->mode;
  program_ = prog;
  cycle_ = 0;
  cycle_limit_ = static_cast<std::uint64_t>(cycles);
  seq_ = 1;
  last_applied_ = 0;
  repeat_ = false;
  late_streak_ = 0;
  last_bad_ = false;
  last_offset_ = {};
  ++stats_.sessions;
  arm_->begin_alter(found->mode);
  next_t0_ = clock_.now() + config_.alter.period;
  return {"ALTER started: " + config_.alter.describe()};
}

std::vector<std::string> ValSimulator::abort_program() {
  if (!active_) return {"*No program executing*"};
  (void)end_session(AbortCode::kProgramStopped);
  return {"Program " + program_ + " stopped"};
}

}  // namespace rac::val
