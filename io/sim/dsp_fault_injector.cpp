#include "io/sim/dsp_fault_injector.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>

namespace rac::sim {
namespace {

constexpr double kMaxMillis = 60000.0;  // a minute: longer is not a fault, it is a dead sensor
constexpr double kMaxDriftLb = 25.0;    // the sensor's rated range
constexpr std::array<std::string_view, 6> kAxisNames{"fx", "fy", "fz", "mx", "my", "mz"};
constexpr std::string_view kUsage =
    "SENSOR FREEZE [ms] | SENSOR SATURATE <axis> [ms] | SENSOR DRIFT <lb> [axis] | SENSOR CLEAR";

std::vector<std::string_view> words_of(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i])) != 0) ++i;
    std::size_t j = i;
    while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j])) == 0) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::optional<double> number(std::string_view w) {
  double v = 0;
  const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> axis_of(std::string_view w) {
  const std::string name = lower(w);
  for (std::size_t i = 0; i < kAxisNames.size(); ++i) {
    if (name == kAxisNames[i]) return static_cast<int>(i);
  }
  return std::nullopt;
}

// A refusal, worded like VAL's own ("*Invalid argument* ...").
struct Refusal {
  std::string why;
};

std::uint64_t duration_samples(const std::vector<std::string_view>& w, std::size_t at) {
  if (w.size() <= at) return 0;  // no duration: until SENSOR CLEAR
  const auto ms = number(w[at]);
  if (!ms || *ms <= 0 || *ms > kMaxMillis) {
    throw Refusal{"duration '" + std::string(w[at]) + "' must be milliseconds, 0 < ms <= 60000"};
  }
  return std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(*ms * jr3::kSampleRateHz / 1000.0)));
}

int required_axis(std::string_view w) {
  const auto axis = axis_of(w);
  if (!axis) throw Refusal{"axis '" + std::string(w) + "' is not one of fx fy fz mx my mz"};
  return *axis;
}

void expect_at_most(const std::vector<std::string_view>& w, std::size_t n) {
  if (w.size() > n) throw Refusal{"unexpected '" + std::string(w[n]) + "' after " + lower(w[0])};
}

DspFaultRequest parse_request(const std::vector<std::string_view>& w) {
  if (w.empty()) throw Refusal{"SENSOR needs a fault"};
  const std::string verb = lower(w[0]);
  DspFaultRequest r;
  if (verb == "freeze") {
    expect_at_most(w, 2);
    r.kind = DspFaultRequest::Kind::kFreeze;
    r.samples = duration_samples(w, 1);
  } else if (verb == "saturate") {
    if (w.size() < 2) throw Refusal{"saturate needs an axis (fx fy fz mx my mz)"};
    expect_at_most(w, 3);
    r.kind = DspFaultRequest::Kind::kSaturate;
    r.axis = required_axis(w[1]);
    r.samples = duration_samples(w, 2);
  } else if (verb == "drift") {
    if (w.size() < 2) throw Refusal{"drift needs an amount in lb (lb·in on a moment axis)"};
    expect_at_most(w, 3);
    const auto lb = number(w[1]);
    if (!lb || std::fabs(*lb) > kMaxDriftLb) {
      throw Refusal{"drift '" + std::string(w[1]) + "' must be a number, |lb| <= 25"};
    }
    r.kind = DspFaultRequest::Kind::kDrift;
    r.amount = *lb;
    if (w.size() == 3) r.axis = required_axis(w[2]);
  } else if (verb == "clear") {
    expect_at_most(w, 1);
    r.kind = DspFaultRequest::Kind::kClear;
  } else {
    throw Refusal{"unknown sensor fault '" + std::string(w[0]) + "'"};
  }
  return r;
}

std::string describe(const DspFaultRequest& r) {
  const auto ms = [&] {
    if (r.samples == 0) return std::string(" until SENSOR CLEAR");
    char buf[48];
    std::snprintf(buf, sizeof buf, " for %.3f ms",
                  static_cast<double>(r.samples) * 1000.0 / jr3::kSampleRateHz);
    return std::string(buf);
  };
  const std::string axis(kAxisNames[static_cast<std::size_t>(r.axis)]);
  switch (r.kind) {
    case DspFaultRequest::Kind::kFreeze:
      return "Sensor frozen" + ms();
    case DspFaultRequest::Kind::kSaturate:
      return "Sensor " + axis + " saturated" + ms();
    case DspFaultRequest::Kind::kDrift: {
      char buf[64];
      std::snprintf(buf, sizeof buf, "Sensor offset drifts %.3f on %s", r.amount, axis.c_str());
      return buf;
    }
    case DspFaultRequest::Kind::kClear:
      return "Sensor faults cleared";
  }
  return "";
}

}  // namespace

std::vector<std::string> DspFaultInjector::command(std::string_view args) {
  try {
    const DspFaultRequest r = parse_request(words_of(args));
    if (!requests_.try_push(r)) {
      ++dropped_;
      return {"*Sensor busy* too many sensor faults pending"};
    }
    return {describe(r)};
  } catch (const Refusal& e) {
    return {"*Invalid argument* " + e.why + " (" + std::string(kUsage) + ")"};
  }
}

void DspFaultInjector::before_sample(jr3::DspEmulator& dsp) noexcept {
  if (drift_ramp_) {  // the last sample took the whole step of the offset
    dsp.faults().set_drift_rate(jr3::Wrench::Zero());
    drift_ramp_ = false;
  }
  run_timers(dsp);
  while (auto r = requests_.try_pop()) apply(*r, dsp);
  // A frozen DSP processes nothing, so the offset moves at the first sample it processes.
  if (freeze_left_ == 0 && !pending_drift_.isZero()) {
    dsp.faults().set_drift_rate(pending_drift_ * jr3::kSampleRateHz);
    pending_drift_.setZero();
    drift_ramp_ = true;
  }
}

void DspFaultInjector::run_timers(jr3::DspEmulator& dsp) noexcept {
  if (freeze_left_ != 0 && freeze_left_ != kUntilCleared && --freeze_left_ == 0) {
    dsp.set_frozen(false);
  }
  for (int i = 0; i < jr3::kAxes; ++i) {
    auto& left = saturate_left_[static_cast<std::size_t>(i)];
    if (left != 0 && left != kUntilCleared && --left == 0) dsp.faults().set_saturated(i, false);
  }
}

void DspFaultInjector::apply(const DspFaultRequest& r, jr3::DspEmulator& dsp) noexcept {
  const std::uint64_t left = r.samples == 0 ? kUntilCleared : r.samples;
  switch (r.kind) {
    case DspFaultRequest::Kind::kFreeze:
      freeze_left_ = left;
      dsp.set_frozen(true);
      break;
    case DspFaultRequest::Kind::kSaturate:
      saturate_left_[static_cast<std::size_t>(r.axis)] = left;
      dsp.faults().set_saturated(r.axis, true);
      break;
    case DspFaultRequest::Kind::kDrift:
      pending_drift_[r.axis] += r.amount;
      break;
    case DspFaultRequest::Kind::kClear:
      clear(dsp);
      break;
  }
}

void DspFaultInjector::clear(jr3::DspEmulator& dsp) noexcept {
  freeze_left_ = 0;
  dsp.set_frozen(false);
  for (int i = 0; i < jr3::kAxes; ++i) {
    saturate_left_[static_cast<std::size_t>(i)] = 0;
    dsp.faults().set_saturated(i, false);
  }
  pending_drift_.setZero();
  drift_ramp_ = false;
  dsp.faults().set_drift_rate(jr3::Wrench::Zero());
  dsp.faults().clear_drift();
}

}  // namespace rac::sim
