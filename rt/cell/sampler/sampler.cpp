#include "rt/cell/sampler/sampler.hpp"

#include <cmath>

namespace rac::cell {
namespace {
const SamplerConfig& validated(const SamplerConfig& c) {
  c.validate();
  return c;
}
}  // namespace

Sampler::Sampler(jr3::DataArea area, const SamplerConfig& config)
    : config_(validated(config)),
      reader_(area, config.read_retries),
      telemetry_(config.telemetry_capacity),
      capture_feed_(config.capture_capacity) {}

const WrenchSample& Sampler::step(rt::Nanos now) noexcept {
  take_requests();
  std::uint32_t flags = read_sensor() | check_dsp_status();
  if ((flags & (sample_flag::kStale | sample_flag::kDspError | sample_flag::kSaturated)) != 0) {
    latched_ |= sample_flag::kSensorFault;
  }
  if (tare_left_ > 0) {
    accumulate_tare();
    flags |= sample_flag::kTaring;
  }
  const jr3::Wrench w = compensate();
  flags |= check_limits(w);
  sample_.seq = cycles_.load(std::memory_order_relaxed);
  sample_.t = now;
  for (int i = 0; i < jr3::kAxes; ++i) sample_.w[static_cast<std::size_t>(i)] = w[i];
  sample_.flags = flags | latched_;
  publish();
  cycles_.store(sample_.seq + 1, std::memory_order_relaxed);
  return sample_;
}

void Sampler::take_requests() noexcept {
  const std::uint32_t clear = clear_requests_.load(std::memory_order_acquire);
  if (clear != clear_seen_) {
    clear_seen_ = clear;
    latched_ = 0;
  }
  const std::uint32_t tare = tare_requests_.load(std::memory_order_acquire);
  if (tare != tare_seen_) {
    tare_seen_ = tare;
    tare_sum_.setZero();
    tare_left_ = config_.tare_samples;
  }
}

// Reads the filter and judges freshness by count1; a failed (torn) read counts as no news.
std::uint32_t Sampler::read_sensor() noexcept {
  std::uint32_t flags = 0;
  if (reader_.read_filter(config_.filter, reading_)) {
    raw_ = reading_.wrench;
    const bool advanced = !have_count1_ || reading_.count1 != last_count1_;
    have_count1_ = true;
    last_count1_ = reading_.count1;
    sample_.count1 = reading_.count1;
    sample_.raw = reading_.raw;
    still_count1_ = advanced ? 0 : still_count1_ + 1;
    if (advanced) flags |= sample_flag::kNewData;
  } else {
    ++still_count1_;
    flags |= sample_flag::kReadFailed;
  }
  if (still_count1_ >= config_.stale_cycles)
    flags |= sample_flag::kStale | sample_flag::kCount1Stopped;
  return flags;
}

// Watchdog (count_x), error and warning words.
std::uint32_t Sampler::check_dsp_status() noexcept {
  std::uint32_t flags = 0;
  const std::uint16_t count_x = reader_.count_x();
  still_count_x_ = count_x == last_count_x_ ? still_count_x_ + 1 : 0;
  last_count_x_ = count_x;
  if (still_count_x_ >= config_.stale_cycles)
    flags |= sample_flag::kStale | sample_flag::kCountXStopped;
  const std::uint16_t errors = reader_.errors();
  if ((errors & jr3::error::kSatAll) != 0) flags |= sample_flag::kSaturated;
  if ((errors & (jr3::error::kFaultMask & ~jr3::error::kSatAll)) != 0)
    flags |= sample_flag::kDspError;
  if ((reader_.warnings() & jr3::warning::kNearSatAll) != 0) flags |= sample_flag::kNearSaturation;
  return flags;
}

jr3::Wrench Sampler::compensate() noexcept {
  const jr3::Wrench w = raw_ - bias_ - config_.gravity;
  if (config_.sensor_to_tool) return *config_.sensor_to_tool * w;
  return w;
}

std::uint32_t Sampler::check_limits(const jr3::Wrench& w) noexcept {
  const bool over = w.head<3>().cwiseAbs().maxCoeff() >= config_.force_limit_lb ||
                    w.tail<3>().cwiseAbs().maxCoeff() >= config_.moment_limit_lbin;
  if (!over) return 0;
  // A faulted sensor's numbers are not forces: a saturated channel reads the ADC rail, and the
  // filters ring with it for a while after. The sensor fault already holds the cell, so only
  // a trusted sensor latches the force limit (and names it as the cause); the live bit still
  // says where the reading is, for the operator's reset.
  if ((latched_ & sample_flag::kSensorFault) == 0) latched_ |= sample_flag::kOverForceLimit;
  return sample_flag::kOverForceNow;
}

void Sampler::accumulate_tare() noexcept {
  tare_sum_ += raw_ - config_.gravity;
  if (--tare_left_ == 0) {
    bias_ = tare_sum_ / static_cast<double>(config_.tare_samples);
    tares_done_.fetch_add(1, std::memory_order_relaxed);
  }
}

void Sampler::publish() noexcept {
  (void)telemetry_.try_push(sample_);
  latest_.publish(sample_);
  if (capture_armed_.load(std::memory_order_acquire)) (void)capture_feed_.try_push(sample_);
}

}  // namespace rac::cell
