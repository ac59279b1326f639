#include "rt/cell/sampler/steady_state_capture.hpp"

#include <cmath>
#include <cstdio>

namespace rac::cell {
namespace {
const CaptureConfig& validated(const CaptureConfig& c) {
  c.validate();
  return c;
}
}  // namespace

std::string describe(const SettleFigures& f) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "settle: n=%d min=%.1f p10=%.1f p50=%.1f p90=%.1f max=%.1f ms; adaptive=%d "
                "settled=%d timeout=%d shaved=%d",
                f.reads, f.min_ms, f.p10_ms, f.p50_ms, f.p90_ms, f.max_ms, f.adaptive, f.fixed,
                f.timeout, f.shaved);
  return buf;
}

SteadyStateCapture::SteadyStateCapture(Sampler& sampler, rt::Clock& clock,
                                       const CaptureConfig& config)
    : sampler_(sampler),
      clock_(clock),
      config_(validated(config)),
      window_(config.window),
      span_(config.adaptive ? config.steady_span : 0) {}

void SteadyStateCapture::drain_old() noexcept {
  while (sampler_.capture_feed().try_pop()) {
  }
}

void SteadyStateCapture::add(const WrenchSample& s) noexcept {
  window_[head_] = s;
  head_ = (head_ + 1) % window_.size();
  if (filled_ < window_.size()) ++filled_;
  if (span_.empty()) return;
  span_[span_head_] = s.wrench();
  span_head_ = (span_head_ + 1) % span_.size();
  if (span_filled_ < span_.size()) ++span_filled_;
}

bool SteadyStateCapture::span_steady() const noexcept {
  if (span_.empty() || span_filled_ < span_.size()) return false;
  jr3::Wrench sum = jr3::Wrench::Zero();
  for (const auto& w : span_) sum += w;
  const double n = static_cast<double>(span_.size());
  const jr3::Wrench mean = sum / n;
  jr3::Wrench var = jr3::Wrench::Zero();
  for (const auto& w : span_) var += (w - mean).cwiseAbs2();
  return (var / n).cwiseSqrt().maxCoeff() < config_.steady_spread;
}

void SteadyStateCapture::summarise(SpatialPattern& out) const noexcept {
  out.samples = filled_;
  out.flags = 0;
  jr3::Wrench sum = jr3::Wrench::Zero();
  for (std::size_t i = 0; i < filled_; ++i) {
    sum += window_[i].wrench();
    out.flags |= window_[i].flags;
  }
  const double n = filled_ == 0 ? 1.0 : static_cast<double>(filled_);
  out.mean = sum / n;
  jr3::Wrench var = jr3::Wrench::Zero();
  for (std::size_t i = 0; i < filled_; ++i) {
    var += (window_[i].wrench() - out.mean).cwiseAbs2();
  }
  out.spread = (var / n).cwiseSqrt();
  out.max_spread = out.spread.maxCoeff();
  out.steady = filled_ == window_.size() && out.max_spread < config_.steady_spread &&
               (out.flags & sample_flag::kUntrusted) == 0;
}

rt::Nanos SteadyStateCapture::shave_for(const RequestGrid& grid, rt::Nanos settled) const noexcept {
  if (grid.period <= 0 || grid.margin <= 0 || grid.last_request <= 0) return 0;
  const rt::Nanos end = settled + config_.window_time;
  const rt::Nanos since = end - grid.last_request;
  if (since < 0) return 0;
  // The latest instant `margin` before a request that is not after the nominal end: the next
  // request if it is due within `margin`, else the one just before the end.
  const rt::Nanos since_prev = since % grid.period;  // the last request before the end
  const rt::Nanos to_next = grid.period - since_prev;
  const rt::Nanos shave = to_next <= grid.margin ? grid.margin - to_next : since_prev + grid.margin;
  return shave <= 2 * grid.margin ? shave : 0;  // a small trim only; else the next request
}

SpatialPattern SteadyStateCapture::capture(const RequestGrid& grid) noexcept {
  SpatialPattern out;
  sampler_.arm_capture(false);
  drain_old();
  head_ = 0;
  filled_ = 0;
  span_head_ = 0;
  span_filled_ = 0;
  const rt::Nanos start = clock_.now();
  out.shaved = shave_for(grid, start + config_.settle);
  const rt::Nanos settled = start + config_.settle - out.shaved;
  sampler_.arm_capture(true);
  bool settled_window = false;  // the window holds only samples from after the settle time
  for (;;) {
    while (auto s = sampler_.capture_feed().try_pop()) {
      if (s->t < start) continue;
      if (!config_.adaptive && s->t < settled) continue;
      add(*s);
      settled_window = filled_ == window_.size() && window_[head_].t >= settled;
    }
    const rt::Nanos now = clock_.now();
    if (filled_ == window_.size()) {
      summarise(out);
      if (config_.adaptive && out.steady && span_steady()) {
        out.end = SpatialPattern::End::kAdaptive;
        break;
      }
      if (!config_.adaptive || settled_window) {
        out.end = SpatialPattern::End::kSettled;
        break;
      }
    }
    if (now - start >= config_.max_wait) {
      summarise(out);
      out.steady = false;
      out.end = SpatialPattern::End::kTimeout;
      break;
    }
    if (!clock_.sleep_until(now + config_.poll)) {
      summarise(out);
      out.steady = false;
      out.end = SpatialPattern::End::kTimeout;
      break;
    }
  }
  sampler_.arm_capture(false);
  out.waited = clock_.now() - start;
  return out;
}

}  // namespace rac::cell
