#include "rt/cell/sampler/sampler_config.hpp"

#include <cmath>
#include <string>

namespace rac::cell {
namespace {
void require(bool ok, const std::string& field, const std::string& reason) {
  if (!ok) throw SamplerConfigError("sampler config: " + field + " " + reason);
}
}  // namespace

void SamplerConfig::validate() const {
  require(filter >= 0 && filter < jr3::kFilterCount, "filter",
          "must be a JR3 filter 0..6, got " + std::to_string(filter));
  require(stale_cycles >= 1 && stale_cycles <= 8000, "stale_cycles",
          "must be 1..8000, got " + std::to_string(stale_cycles));
  require(std::isfinite(force_limit_lb) && force_limit_lb > 0, "force_limit_lb", "must be > 0");
  require(std::isfinite(moment_limit_lbin) && moment_limit_lbin > 0, "moment_limit_lbin",
          "must be > 0");
  require(read_retries >= 0 && read_retries <= 64, "read_retries", "must be 0..64");
  require(telemetry_capacity >= 1, "telemetry_capacity", "must be >= 1");
  require(capture_capacity >= 1, "capture_capacity", "must be >= 1");
  require(tare_samples >= 1, "tare_samples", "must be >= 1");
  require(gravity.allFinite(), "gravity", "must be finite");
  require(!sensor_to_tool || sensor_to_tool->allFinite(), "sensor_to_tool", "must be finite");
}

void CaptureConfig::validate() const {
  require(adaptive || settle >= kMinimumSettle, "settle",
          "must be >= 362 ms (BRIEF's budget) unless adaptive, got " +
              std::to_string(rt::to_millis(settle)) + " ms");
  require(settle >= 0, "settle", "must be >= 0");
  require(window >= 2, "window", "must hold at least 2 samples");
  require(steady_span >= window, "steady_span", "must hold at least the window's samples");
  require(std::isfinite(steady_spread) && steady_spread > 0, "steady_spread", "must be > 0");
  require(max_wait > settle, "max_wait", "must be longer than settle");
  require(poll > 0, "poll", "must be > 0");
}

}  // namespace rac::cell
