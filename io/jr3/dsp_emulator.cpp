#include "io/jr3/dsp_emulator.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>

namespace rac::jr3 {
namespace {
constexpr double kSampleSeconds = 1.0 / kSampleRateHz;

std::uint16_t whole_units(double v) {
  return static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 65535L));
}
}  // namespace

DspEmulator::DspEmulator(DataArea area, const DspConfig& config)
    : area_(area),
      config_(config),
      faults_(config.noise_seed),
      full_scale_(config.default_full_scale) {
  for (auto& set : offset_sets_) set = Wrench::Zero();
  initialise_area();
}

void DspEmulator::initialise_area() noexcept {
  for (std::uint32_t w = 0; w < kDataAreaWords; ++w) area_.store(w, 0);
  for (int i = 0; i < kAxes; ++i) {
    const auto u = static_cast<std::uint32_t>(i);
    area_.store(offset::kDefaultFullScale + u, whole_units(config_.default_full_scale[i]));
    area_.store(offset::kMinFullScale + u, whole_units(config_.min_full_scale[i]));
    area_.store(offset::kMaxFullScale + u, whole_units(config_.max_full_scale[i]));
  }
  for (int i = 0; i < kForceArrayChannels; ++i) {
    area_.store(offset::kFullScale + static_cast<std::uint32_t>(i), whole_units(full_scale_[i]));
  }
  area_.store(offset::kVectAxes, 0x3f);
  area_.store(offset::kPeakAddress, static_cast<std::uint16_t>(offset::filter(0)));
  area_.store(offset::kNearSatValue, config_.near_sat_value);
  area_.store(offset::kSatValue, config_.sat_value);
  area_.store(offset::kRateAddress, static_cast<std::uint16_t>(offset::filter(2)));
  area_.store(offset::kSerialNo, config_.serial_no);
  area_.store(offset::kModelNo, config_.model_no);
  area_.store(offset::kUnits, kUnitsLbInLbMils);
  std::atomic_thread_fence(std::memory_order_release);
}

void DspEmulator::step(const Wrench& raw) noexcept {
  if (frozen_) return;
  ++steps_;
  area_.store(offset::kCountX, static_cast<std::uint16_t>(steps_));
  if (steps_ % slow_down_ == 0) process(raw);
  handle_command();
}

void DspEmulator::process(const Wrench& raw) noexcept {
  // Open the update: the sequence word goes odd before any data word changes.
  area_.store(offset::kEmulatorUpdateSeq, ++update_seq_);
  std::atomic_thread_fence(std::memory_order_release);

  std::uint16_t warnings = 0;
  std::uint16_t errors = 0;
  const Wrench clipped = write_raw(faults_.apply(raw, kSampleSeconds), warnings, errors);
  const Wrench decoupled = config_.decoupling * clipped;
  filter0_ = (transform_ * (decoupled - offset_sets_[offset_set_])).array();
  const std::uint32_t updated = chain_.step(filter0_);
  write_force_array(offset::filter(0), filter0_);
  for (int k = 1; k <= FilterChain::kStages; ++k) {
    if ((updated & (1u << (k - 1))) == 0) continue;
    write_force_array(offset::filter(k), chain_.output(k));
    area_.store(offset::count(k), static_cast<std::uint16_t>(area_.load(offset::count(k)) + 1));
  }
  update_peaks();
  update_rate();
  update_thresholds();
  area_.store(offset::kWarnings, warnings);
  area_.store(offset::kErrors, static_cast<std::uint16_t>(errors | injected_errors_));

  // Close the update: count1 went up above; the sequence word goes even last.
  area_.store_release(offset::kEmulatorUpdateSeq, ++update_seq_);
}

Wrench DspEmulator::write_raw(const Wrench& raw, std::uint16_t& warnings,
                              std::uint16_t& errors) noexcept {
  const auto near = static_cast<int>(area_.load(offset::kNearSatValue));
  const auto sat = static_cast<int>(area_.load(offset::kSatValue));
  Wrench clipped;
  for (int i = 0; i < kAxes; ++i) {
    const double fs = config_.default_full_scale[i];
    const bool forced = ((faults_.saturated_mask() >> i) & 1u) != 0;
    const std::int16_t counts = forced ? std::int16_t{32767} : units_to_counts(raw[i], fs);
    area_.store(offset::raw_data(1 + i) - 1, static_cast<std::uint16_t>(steps_));  // raw_time
    area_.store_signed(offset::raw_data(1 + i), counts);
    const int magnitude = std::abs(static_cast<int>(counts));
    if (magnitude >= sat) errors = static_cast<std::uint16_t>(errors | (error::kSatFx << i));
    if (magnitude >= near)
      warnings = static_cast<std::uint16_t>(warnings | (warning::kNearSatFx << i));
    clipped[i] = counts_to_units(counts, fs);
  }
  return clipped;
}

void DspEmulator::write_force_array(std::uint32_t at, const Channels& data) noexcept {
  for (int i = 0; i < kAxes; ++i) {
    area_.store_signed(at + static_cast<std::uint32_t>(i),
                       units_to_counts(data[i], full_scale_[i]));
  }
  const std::uint16_t axes = area_.load(offset::kVectAxes);
  double f2 = 0;
  double m2 = 0;
  for (int i = 0; i < 3; ++i) {
    if ((axes >> i) & 1u) f2 += data[i] * data[i];
    if ((axes >> (i + 3)) & 1u) m2 += data[i + 3] * data[i + 3];
  }
  area_.store_signed(at + 6, units_to_counts(std::sqrt(f2), full_scale_[6]));
  area_.store_signed(at + 7, units_to_counts(std::sqrt(m2), full_scale_[7]));
}

void DspEmulator::update_peaks() noexcept {
  const std::uint32_t at = area_.load(offset::kPeakAddress);
  if (at + kForceArrayChannels > kDataAreaWords) return;
  if (chain_.samples() == 1) (void)reset_peaks();  // the first sample starts the capture
  for (std::uint32_t i = 0; i < kForceArrayChannels; ++i) {
    const std::int16_t v = area_.load_signed(at + i);
    if (v < area_.load_signed(offset::kMinimumData + i))
      area_.store_signed(offset::kMinimumData + i, v);
    if (v > area_.load_signed(offset::kMaximumData + i))
      area_.store_signed(offset::kMaximumData + i, v);
  }
}

void DspEmulator::update_rate() noexcept {
  const std::uint16_t divisor = area_.load(offset::kRateDivisor);
  const std::uint32_t at = area_.load(offset::kRateAddress);
  if (divisor == 0 || at + kForceArrayChannels > kDataAreaWords) return;
  const auto count = static_cast<std::uint16_t>(area_.load(offset::kRateCount) + 1);
  if (count < divisor) {
    area_.store(offset::kRateCount, count);
    return;
  }
  for (std::uint32_t i = 0; i < kForceArrayChannels; ++i) {
    const std::int16_t v = area_.load_signed(at + i);
    area_.store_signed(offset::kRateData + i, static_cast<std::int16_t>(v - rate_base_[i]));
    rate_base_[i] = v;
  }
  area_.store(offset::kRateCount, 0);
}

void DspEmulator::update_thresholds() noexcept {
  const std::uint32_t env = offset::load_envelope(0);
  const std::uint16_t latch = area_.load(env + envelope::kLatchBits);
  const int ge = std::min<int>(area_.load(env + envelope::kNumberGe), envelope::kMaxThresholds);
  const int le =
      std::min<int>(area_.load(env + envelope::kNumberLe), envelope::kMaxThresholds - ge);
  std::uint16_t bits = 0;
  for (int i = 0; i < ge + le; ++i) {
    const std::uint32_t t = env + envelope::kThresholds + 3u * static_cast<std::uint32_t>(i);
    const std::uint32_t address = area_.load(t);
    if (address >= kDataAreaWords) continue;
    const std::int16_t value = area_.load_signed(address);
    const std::int16_t threshold = area_.load_signed(t + 1);
    const bool hit = i < ge ? value >= threshold : value <= threshold;
    if (hit) bits = static_cast<std::uint16_t>(bits | area_.load(t + 2));
  }
  const std::uint16_t previous = area_.load(offset::kThresholdBits);
  area_.store(offset::kThresholdBits, static_cast<std::uint16_t>((previous & latch) | bits));
}

}  // namespace rac::jr3
