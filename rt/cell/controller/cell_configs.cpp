// The parts' configurations from rac.toml, scaled to the sampler's rate on these links.
#include <algorithm>
#include <cmath>

#include "rt/cell/controller/cell_impl.hpp"

namespace rac::cell {

double sampler_rate(const SensorConfig& s, const rt::Clock& clock) {
  return clock.kind() == rt::ClockKind::kSim ? s.sim_rate_hz : s.rate_hz;
}

// stale_cycles and the tare's 400 samples are given for 8 kHz: keep their durations (5 ms,
// 50 ms) at a lower sampler rate.
SamplerConfig sampler_config(const SensorConfig& s, double rate_hz) {
  SamplerConfig c;
  const double scale = rate_hz / 8000.0;
  c.filter = s.filter;
  c.stale_cycles = std::max(2, static_cast<int>(std::lround(s.stale_cycles * scale)));
  c.tare_samples = std::max(8, static_cast<int>(std::lround(c.tare_samples * scale)));
  c.force_limit_lb = s.force_limit_lb;
  c.moment_limit_lbin = s.moment_limit_lbin;
  c.validate();
  return c;
}

CaptureConfig capture_config(const SensorConfig& s, double rate_hz) {
  CaptureConfig c;
  c.settle = rt::from_seconds(s.settle_s);
  c.window = static_cast<std::size_t>(std::max(2.0, std::round(s.window_s * rate_hz)));
  c.adaptive = s.adaptive_settle;
  c.steady_span =
      std::max(c.window, static_cast<std::size_t>(std::round(s.steady_span_s * rate_hz)));
  c.steady_spread = s.steady_spread_lb;
  c.window_time = static_cast<rt::Nanos>(static_cast<double>(c.window) * 1e9 / rate_hz);
  c.validate();
  return c;
}

AlterSchedulerConfig alter_config(const AlterConfig& a, int baud) {
  AlterSchedulerConfig c;
  c.timing.period = rt::from_millis(a.period_ms);
  c.timing.baud = baud;
  c.near_miss_fraction = a.near_miss_fraction;
  c.max_linear_step = a.max_linear_mm;
  c.max_angle_step = a.max_angular_deg;
  return c;
}

}  // namespace rac::cell
