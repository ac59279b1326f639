// The DSP emulator's command words (memory_map.hpp Command): executed at the end of a step,
// acknowledged by writing 0 (done) or 0xFFFF (-1, rejected) into command_word0.
#include <Eigen/LU>
#include <atomic>
#include <cmath>

#include "io/jr3/dsp_emulator.hpp"
#include "io/jr3/transform.hpp"

namespace rac::jr3 {

void DspEmulator::handle_command() noexcept {
  if (commands_ignored_) return;
  const std::uint16_t word = area_.load(offset::kCommandWord0);
  if (word == 0) return;
  const auto code = static_cast<Command>(word & 0xFF00u);
  const int n = word & 0x00FF;
  bool ok = false;
  switch (code) {
    case Command::kUseTransform:
      ok = n < 16 && use_transform(n);
      break;
    case Command::kUseOffsetSet:
      ok = n < 16 && use_offset_set(n);
      break;
    case Command::kSetOffsets:
      ok = n == 0 && take_offsets();
      break;
    case Command::kResetOffsets:
      ok = n == 0 && reset_offsets();
      break;
    case Command::kSetFullScales:
      ok = n == 0 && take_full_scales();
      break;
    case Command::kResetPeaks:
      ok = n == 0 && reset_peaks();
      break;
    case Command::kNone:
      break;
  }
  area_.store_release(offset::kCommandWord0, ok ? 0 : 0xFFFF);
}

bool DspEmulator::use_transform(int n) noexcept {
  std::array<Link, kMaxLinks> links{};
  const std::uint32_t at = offset::transform(n);
  for (std::uint32_t i = 0; i < kMaxLinks; ++i) {
    const std::uint16_t type = area_.load(at + 2 * i);
    if (type > static_cast<std::uint16_t>(LinkType::kNegate)) return false;
    links[i] = decode_link(type, area_.load(at + 2 * i + 1));
    if (links[i].type == LinkType::kEnd) break;
  }
  const WrenchMatrix next = chain_matrix(links.data(), kMaxLinks);
  const WrenchMatrix next_inverse = next.inverse();
  if (!next_inverse.allFinite()) return false;
  const WrenchMatrix change = next * transform_inverse_;
  chain_.transform(change);  // filtered data re-expressed in the new frame at once
  filter0_ = (change * filter0_.matrix()).array();
  transform_ = next;
  transform_inverse_ = next_inverse;
  area_.store(offset::kTransformNum, static_cast<std::uint16_t>(n));
  republish_filters();
  return true;
}

void DspEmulator::set_offsets(const Wrench& sensor_frame) noexcept {
  const Channels change = (transform_ * (sensor_frame - offset_sets_[offset_set_])).array();
  chain_.shift(change);
  filter0_ -= change;
  offset_sets_[offset_set_] = sensor_frame;
  write_offsets();
  republish_filters();
}

// The filter words as they are after a change of offsets, transform or full scales, written
// at once under the update sequence (the reader never sees half of it).
void DspEmulator::republish_filters() noexcept {
  area_.store(offset::kEmulatorUpdateSeq, ++update_seq_);
  std::atomic_thread_fence(std::memory_order_release);
  write_force_array(offset::filter(0), filter0_);
  for (int k = 1; k <= FilterChain::kStages; ++k)
    write_force_array(offset::filter(k), chain_.output(k));
  area_.store_release(offset::kEmulatorUpdateSeq, ++update_seq_);
}

void DspEmulator::write_offsets() noexcept {
  for (int i = 0; i < kAxes; ++i) {
    area_.store_signed(offset::kOffsets + static_cast<std::uint32_t>(i),
                       units_to_counts(offset_sets_[offset_set_][i], full_scale_[i]));
  }
  area_.store(offset::kOffsetNum, static_cast<std::uint16_t>(offset_set_));
}

bool DspEmulator::use_offset_set(int n) noexcept {
  const Channels change = (transform_ * (offset_sets_[n] - offset_sets_[offset_set_])).array();
  chain_.shift(change);
  filter0_ -= change;
  offset_set_ = n;
  write_offsets();
  republish_filters();
  return true;
}

bool DspEmulator::take_offsets() noexcept {
  Wrench written;
  for (int i = 0; i < kAxes; ++i) {
    written[i] = counts_to_units(
        area_.load_signed(offset::kOffsets + static_cast<std::uint32_t>(i)), full_scale_[i]);
  }
  set_offsets(written);
  return true;
}

bool DspEmulator::reset_offsets() noexcept {
  const Wrench reading = chain_.output(2).matrix();
  set_offsets(offset_sets_[offset_set_] + transform_inverse_ * reading);
  return true;
}

bool DspEmulator::take_full_scales() noexcept {
  std::array<double, kForceArrayChannels> next{};
  for (int i = 0; i < kForceArrayChannels; ++i) {
    next[i] = area_.load(offset::kFullScale + static_cast<std::uint32_t>(i));
    if (next[i] < config_.min_full_scale[i] || next[i] > config_.max_full_scale[i]) {
      for (int j = 0; j < kForceArrayChannels; ++j) {  // rejected: show the scales in force
        area_.store(offset::kFullScale + static_cast<std::uint32_t>(j),
                    static_cast<std::uint16_t>(std::lround(full_scale_[j])));
      }
      return false;
    }
  }
  full_scale_ = next;
  write_offsets();
  republish_filters();  // offsets are shown in counts of the new scales
  return true;
}

bool DspEmulator::reset_peaks() noexcept {
  const std::uint32_t at = area_.load(offset::kPeakAddress);
  if (at + kForceArrayChannels > kDataAreaWords) return false;
  for (std::uint32_t i = 0; i < kForceArrayChannels; ++i) {
    const std::int16_t v = area_.load_signed(at + i);
    area_.store_signed(offset::kMinimumData + i, v);
    area_.store_signed(offset::kMaximumData + i, v);
  }
  return true;
}

}  // namespace rac::jr3
