#include "rt/cell/controller/sampler_sensor_port.hpp"

#include <algorithm>
#include <cstdio>

namespace rac::cell {
namespace {
constexpr rt::Nanos kPoll = rt::kNanosPerMilli;
constexpr rt::Nanos kTareTimeout = rt::kNanosPerSecond;  // 400 samples take 50 ms
}  // namespace

SamplerSensorPort::SamplerSensorPort(Sampler& sampler, SamplerThread& thread,
                                     SteadyStateCapture& capture, Safety& safety, rt::Clock& clock,
                                     std::function<RequestGrid()> grid)
    : sampler_(sampler),
      thread_(thread),
      capture_(capture),
      safety_(safety),
      clock_(clock),
      grid_(std::move(grid)) {}

std::optional<Wrench> SamplerSensorPort::bias() {
  // The tare is taken in free space at the start height, after the transient of the last
  // move back up has settled. What the sensor reads there just before the tare is how far
  // the bias moved since the last one (drift, or a load on the gripper).
  const SpatialPattern before = capture_.capture();
  if ((before.flags & sample_flag::kUntrusted) != 0) return std::nullopt;
  const std::uint64_t done = sampler_.tares_done();
  sampler_.request_tare();
  const rt::Nanos give_up = clock_.now() + kTareTimeout;
  while (sampler_.tares_done() == done) {
    if (clock_.now() >= give_up || !clock_.sleep_until(clock_.now() + kPoll)) return std::nullopt;
  }
  return before.mean;
}

std::optional<SteadyReading> SamplerSensorPort::read_steady() {
  last_ = capture_.capture(grid_ ? grid_() : RequestGrid{});
  settles_.push_back(last_.waited);
  ++ends_[static_cast<int>(last_.end)];
  shaved_ += last_.shaved > 0 ? 1 : 0;
  if ((last_.flags & sample_flag::kUntrusted) != 0 || safety_.active(SafetyCause::kSensorFault)) {
    return std::nullopt;
  }
  if (last_.end == SpatialPattern::End::kTimeout && last_.samples == 0) return std::nullopt;
  SteadyReading r;
  r.wrench = last_.mean;
  r.spread = last_.spread;
  r.steady = last_.steady;
  r.peak_during_move_lb = thread_.peak();
  thread_.reset_peak();  // the next window starts with the next move
  return r;
}

std::string SamplerSensorPort::take_settle_summary() {
  if (settles_.empty()) return "";
  std::sort(settles_.begin(), settles_.end());
  const auto at = [&](double q) {
    return rt::to_millis(
        settles_[static_cast<std::size_t>(q * static_cast<double>(settles_.size() - 1))]);
  };
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "settle: n=%zu min=%.1f p10=%.1f p50=%.1f p90=%.1f max=%.1f ms; adaptive=%d "
                "settled=%d timeout=%d shaved=%d",
                settles_.size(), at(0), at(0.1), at(0.5), at(0.9), at(1), ends_[1], ends_[0],
                ends_[2], shaved_);
  settles_.clear();
  ends_[0] = ends_[1] = ends_[2] = 0;
  shaved_ = 0;
  return buf;
}

}  // namespace rac::cell
