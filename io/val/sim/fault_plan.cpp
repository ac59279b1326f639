#include "io/val/sim/fault_plan.hpp"

#include <array>
#include <charconv>
#include <cstdio>
#include <utility>

#include "io/val/val_error.hpp"

namespace rac::val {
namespace {

struct KindInfo {
  std::string_view name;
  FaultKind kind;
  bool needs_arg;
  double default_arg;
};

constexpr std::array<KindInfo, 10> kKinds{{
    {"squeeze", FaultKind::kSqueeze, true, 0},
    {"drop", FaultKind::kDrop, false, 0},
    {"badcheck", FaultKind::kBadCheck, false, 0},
    {"garbage", FaultKind::kGarbage, false, 16},
    {"truncate", FaultKind::kTruncate, false, 0},
    {"oversize", FaultKind::kOversize, false, 10240},
    {"break", FaultKind::kBreak, false, 0},
    {"silent", FaultKind::kSilent, false, 0},
    {"joint", FaultKind::kJoint, false, 0},
    {"estop", FaultKind::kEStop, false, 0},
}};

[[noreturn]] void bad(std::string_view spec, const std::string& why) {
  throw ConfigError("fault '" + std::string(spec) + "': " + why +
                    " (expected kind@cycle[:arg], kinds: squeeze drop badcheck garbage truncate "
                    "oversize break silent joint estop)");
}

}  // namespace

Fault parse_fault(std::string_view spec, std::uint64_t current_cycle) {
  const auto at = spec.find('@');
  if (at == std::string_view::npos) bad(spec, "no '@cycle'");
  const std::string_view name = spec.substr(0, at);
  const KindInfo* info = nullptr;
  for (const auto& k : kKinds) {
    if (k.name == name) info = &k;
  }
  if (info == nullptr) bad(spec, "unknown kind '" + std::string(name) + "'");
  std::string_view rest = spec.substr(at + 1);
  std::string_view arg_text;
  if (const auto colon = rest.find(':'); colon != std::string_view::npos) {
    arg_text = rest.substr(colon + 1);
    rest = rest.substr(0, colon);
  }
  bool relative = false;
  if (!rest.empty() && rest.front() == '+') {
    relative = true;
    rest.remove_prefix(1);
  }
  std::uint64_t cycle = 0;
  const auto [p, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), cycle);
  if (ec != std::errc{} || p != rest.data() + rest.size()) bad(spec, "cycle is not a number");
  if (relative) cycle += current_cycle;
  if (cycle == 0) bad(spec, "cycle must be >= 1");
  Fault f{info->kind, cycle, info->default_arg};
  if (!arg_text.empty()) {
    double v = 0;
    const auto [q, ec2] = std::from_chars(arg_text.data(), arg_text.data() + arg_text.size(), v);
    if (ec2 != std::errc{} || q != arg_text.data() + arg_text.size() || v < 0) {
      bad(spec, "argument is not a non-negative number");
    }
    f.arg = v;
  } else if (info->needs_arg) {
    bad(spec, "needs ':MS'");
  }
  if ((f.kind == FaultKind::kGarbage || f.kind == FaultKind::kOversize) &&
      (f.arg < 1 || f.arg > 1e6)) {
    bad(spec, "byte count must be 1..1000000");
  }
  return f;
}

std::string to_string(const Fault& f) {
  for (const auto& k : kKinds) {
    if (k.kind != f.kind) continue;
    std::string out = std::string(k.name) + "@" + std::to_string(f.cycle);
    if (k.needs_arg || k.default_arg != 0) {
      char buf[32];
      std::snprintf(buf, sizeof buf, ":%g", f.arg);
      out += buf;
    }
    return out;
  }
  return "?";
}

const Fault* FaultPlan::find(FaultKind kind, std::uint64_t cycle) const noexcept {
  for (const auto& f : faults_) {
    if (f.kind == kind && f.cycle == cycle) return &f;
  }
  return nullptr;
}

bool FaultPlan::silent_at(std::uint64_t cycle) const noexcept {
  for (const auto& f : faults_) {
    if (f.kind == FaultKind::kSilent && f.cycle <= cycle) return true;
  }
  return false;
}

}  // namespace rac::val
