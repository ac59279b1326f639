#include "rt/cell/controller/sampler_sensor_port.hpp"

#include <algorithm>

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

SettleFigures SamplerSensorPort::take_settle() {
  SettleFigures f;
  if (settles_.empty()) return f;
  std::sort(settles_.begin(), settles_.end());
  const auto at = [&](double q) {
    return rt::to_millis(
        settles_[static_cast<std::size_t>(q * static_cast<double>(settles_.size() - 1))]);
  };
  f.reads = static_cast<int>(settles_.size());
  f.min_ms = at(0);
  f.p10_ms = at(0.1);
  f.p50_ms = at(0.5);
  f.p90_ms = at(0.9);
  f.max_ms = at(1);
  f.fixed = ends_[static_cast<int>(SpatialPattern::End::kSettled)];
  f.adaptive = ends_[static_cast<int>(SpatialPattern::End::kAdaptive)];
  f.timeout = ends_[static_cast<int>(SpatialPattern::End::kTimeout)];
  f.shaved = shaved_;
  settles_.clear();
  ends_[0] = ends_[1] = ends_[2] = 0;
  shaved_ = 0;
  return f;
}

}  // namespace rac::cell
