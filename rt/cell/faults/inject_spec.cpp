#include "rt/cell/faults/inject_spec.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace rac::cell {
namespace {

// What each kind needs: the WHERE keys it requires and the ARG it takes.
enum class Arg : std::uint8_t { kNone, kMillis, kPounds, kAxis };
struct KindRule {
  FaultKind kind;
  std::string_view name;
  bool needs_cycle;
  bool needs_insertion;
  bool needs_step;
  Arg arg;
};
constexpr std::array<KindRule, 13> kRules{{
    {FaultKind::kAlterStall, "alter-stall", true, false, false, Arg::kMillis},
    {FaultKind::kAlterSqueeze, "alter-squeeze", true, false, false, Arg::kMillis},
    {FaultKind::kFrameCorrupt, "frame-corrupt", true, false, false, Arg::kNone},
    {FaultKind::kGarbage, "garbage", true, false, false, Arg::kNone},
    {FaultKind::kDropRequest, "drop-request", true, false, false, Arg::kNone},
    {FaultKind::kValEStop, "val-estop", true, false, false, Arg::kNone},
    {FaultKind::kOversizeFrame, "oversize-frame", true, false, false, Arg::kNone},
    {FaultKind::kLineBreak, "line-break", false, true, true, Arg::kNone},
    {FaultKind::kValSilent, "val-silent", false, true, true, Arg::kNone},
    {FaultKind::kSensorFreeze, "sensor-freeze", false, true, true, Arg::kMillis},
    {FaultKind::kSaturate, "saturate", false, true, true, Arg::kAxis},
    {FaultKind::kDrift, "drift", false, true, false, Arg::kPounds},
    {FaultKind::kNncStall, "nnc-stall", false, true, true, Arg::kMillis},
}};
constexpr std::array<std::string_view, 6> kAxes{"fx", "fy", "fz", "mx", "my", "mz"};

[[noreturn]] void fail(std::string_view spec, const std::string& why) {
  throw InjectSpecError("bad fault spec '" + std::string(spec) + "': " + why);
}

std::uint64_t parse_count(std::string_view spec, std::string_view key, std::string_view v) {
  std::uint64_t n = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  if (ec != std::errc() || end != v.data() + v.size()) {
    fail(spec, std::string(key) + " wants a whole number, got '" + std::string(v) + "'");
  }
  if (n == 0) fail(spec, std::string(key) + " counts from 1");
  return n;
}

void parse_where(std::string_view spec, std::string_view where, InjectSpec& out) {
  if (where.empty()) fail(spec, "nothing after '@' (want e.g. cycle=120 or insertion=2,step=10)");
  while (!where.empty()) {
    const auto comma = where.find(',');
    const std::string_view item = where.substr(0, comma);
    where = comma == std::string_view::npos ? std::string_view{} : where.substr(comma + 1);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos) fail(spec, "'" + std::string(item) + "' is not KEY=N");
    const std::string_view key = item.substr(0, eq);
    const std::uint64_t n = parse_count(spec, key, item.substr(eq + 1));
    std::optional<std::uint64_t>* slot = key == "cycle"       ? &out.cycle
                                         : key == "insertion" ? &out.insertion
                                         : key == "step"      ? &out.step
                                         : key == "count"     ? &out.count
                                                              : nullptr;
    if (slot == nullptr) {
      fail(spec, "unknown key '" + std::string(key) + "' (cycle, insertion, step, count)");
    }
    if (slot->has_value()) fail(spec, "key '" + std::string(key) + "' given twice");
    *slot = n;
  }
}

double parse_quantity(std::string_view spec, std::string_view arg, std::string_view unit) {
  if (arg.size() <= unit.size() || arg.substr(arg.size() - unit.size()) != unit) {
    fail(spec, "argument '" + std::string(arg) + "' wants a number in " + std::string(unit));
  }
  const std::string number(arg.substr(0, arg.size() - unit.size()));
  double v = 0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
  if (ec != std::errc() || end != number.data() + number.size() || !std::isfinite(v)) {
    fail(spec, "'" + number + "' is not a number");
  }
  if (v < 0 || v > 1e6) fail(spec, "'" + std::string(arg) + "' is out of range");
  return v;
}

void parse_arg(std::string_view spec, const KindRule& rule, std::optional<std::string_view> arg,
               InjectSpec& out) {
  if (rule.arg == Arg::kNone) {
    if (arg) fail(spec, std::string(rule.name) + " takes no argument");
    return;
  }
  if (!arg || arg->empty()) fail(spec, std::string(rule.name) + " needs an argument after ':'");
  switch (rule.arg) {
    case Arg::kMillis:
      out.millis = parse_quantity(spec, *arg, "ms");
      break;
    case Arg::kPounds:
      out.pounds = parse_quantity(spec, *arg, "lb");
      break;
    case Arg::kAxis:
      for (std::size_t i = 0; i < kAxes.size(); ++i) {
        if (*arg == kAxes[i]) out.axis = static_cast<int>(i);
      }
      if (!out.axis) fail(spec, "axis '" + std::string(*arg) + "' is not one of fx fy fz mx my mz");
      break;
    case Arg::kNone:
      break;
  }
}

}  // namespace

std::string_view to_string(FaultKind kind) noexcept {
  for (const auto& r : kRules) {
    if (r.kind == kind) return r.name;
  }
  return "unknown";
}

std::string_view axis_name(int axis) noexcept {
  if (axis < 0 || axis >= static_cast<int>(kAxes.size())) return "?";
  return kAxes[static_cast<std::size_t>(axis)];
}

InjectSpec parse_inject_spec(std::string_view spec) {
  InjectSpec out;
  out.text = std::string(spec);
  const auto at = spec.find('@');
  if (at == std::string_view::npos) fail(spec, "missing '@' (grammar: KIND@WHERE[:ARG])");
  const std::string_view kind = spec.substr(0, at);
  const KindRule* rule = nullptr;
  for (const auto& r : kRules) {
    if (r.name == kind) rule = &r;
  }
  if (rule == nullptr) fail(spec, "unknown fault kind '" + std::string(kind) + "'");
  out.kind = rule->kind;
  std::string_view rest = spec.substr(at + 1);
  std::optional<std::string_view> arg;
  if (const auto colon = rest.find(':'); colon != std::string_view::npos) {
    arg = rest.substr(colon + 1);
    rest = rest.substr(0, colon);
  }
  parse_where(spec, rest, out);
  if (rule->needs_cycle != out.cycle.has_value()) {
    fail(spec,
         std::string(rule->name) + (rule->needs_cycle ? " needs" : " does not take") + " cycle=N");
  }
  if (rule->needs_insertion != out.insertion.has_value()) {
    fail(spec, std::string(rule->name) + (rule->needs_insertion ? " needs" : " does not take") +
                   " insertion=N");
  }
  if (rule->needs_step != out.step.has_value()) {
    fail(spec,
         std::string(rule->name) + (rule->needs_step ? " needs" : " does not take") + " step=N");
  }
  if (out.count && !out.cycle && !out.step) {
    fail(spec, "count=N repeats a fault on consecutive cycles or steps: " +
                   std::string(rule->name) + " has neither");
  }
  if (out.count && *out.count > kMaxFaultCount) {
    fail(spec,
         "count " + std::to_string(*out.count) + " is above " + std::to_string(kMaxFaultCount));
  }
  parse_arg(spec, *rule, arg, out);
  return out;
}

std::vector<InjectSpec> expand_count(const InjectSpec& spec) {
  std::vector<InjectSpec> out;
  const std::uint64_t n = spec.count.value_or(1);
  for (std::uint64_t i = 0; i < n; ++i) {
    InjectSpec one = spec;
    one.count.reset();
    if (one.cycle)
      *one.cycle += i;
    else if (one.step)
      *one.step += i;
    if (n > 1) one.text += " (" + std::to_string(i + 1) + " of " + std::to_string(n) + ")";
    out.push_back(std::move(one));
  }
  return out;
}

}  // namespace rac::cell
