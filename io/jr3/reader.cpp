#include "io/jr3/reader.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace rac::jr3 {

const char* to_string(CommandStatus status) noexcept {
  switch (status) {
    case CommandStatus::kDone:
      return "done";
    case CommandStatus::kRejected:
      return "rejected";
    case CommandStatus::kTimeout:
      return "timeout";
    case CommandStatus::kBusy:
      return "busy";
  }
  return "?";
}

Reader::Reader(DataArea area, int max_retries) noexcept
    : area_(area), max_retries_(max_retries < 0 ? 0 : max_retries) {
  refresh_full_scales();
}

void Reader::refresh_full_scales() noexcept {
  for (int i = 0; i < kForceArrayChannels; ++i) {
    full_scale_[i] = area_.load(offset::kFullScale + static_cast<std::uint32_t>(i));
  }
}

bool Reader::read_filter(int k, FilterReading& out) noexcept {
  if (k < 0 || k >= kFilterCount) return false;
  const std::uint32_t at = offset::filter(k);
  std::array<std::int16_t, kForceArrayChannels> counts{};
  std::array<std::int16_t, kAxes> raw{};
  for (int attempt = 0; attempt <= max_retries_; ++attempt) {
    // Seqlock order: sequence and count1 first (acquire), data, then fence and re-check.
    const std::uint16_t seq_before = area_.load_acquire(offset::kEmulatorUpdateSeq);
    const std::uint16_t count_before = area_.load_acquire(offset::kCount1);
    for (std::uint32_t i = 0; i < kForceArrayChannels; ++i) counts[i] = area_.load_signed(at + i);
    for (int i = 0; i < kAxes; ++i) raw[i] = area_.load_signed(offset::raw_data(1 + i));
    std::atomic_thread_fence(std::memory_order_acquire);
    const std::uint16_t count_after = area_.load(offset::kCount1);
    const std::uint16_t seq_after = area_.load(offset::kEmulatorUpdateSeq);
    if (count_before != count_after || seq_before != seq_after || (seq_before & 1u) != 0) {
      ++torn_attempts_;
      continue;
    }
    for (int i = 0; i < kAxes; ++i) out.wrench[i] = counts_to_units(counts[i], full_scale_[i]);
    out.v1 = counts_to_units(counts[6], full_scale_[6]);
    out.v2 = counts_to_units(counts[7], full_scale_[7]);
    out.count1 = count_after;
    out.raw = raw;
    out.retries = static_cast<std::uint16_t>(attempt);
    return true;
  }
  ++failed_reads_;
  return false;
}

std::optional<FilterReading> Reader::read_filter(int k) noexcept {
  FilterReading r;
  if (read_filter(k, r)) return r;
  return std::nullopt;
}

PeakReading Reader::read_peaks() const noexcept {
  PeakReading p;
  for (int i = 0; i < kForceArrayChannels; ++i) {
    const auto u = static_cast<std::uint32_t>(i);
    p.min[i] = counts_to_units(area_.load_signed(offset::kMinimumData + u), full_scale_[i]);
    p.max[i] = counts_to_units(area_.load_signed(offset::kMaximumData + u), full_scale_[i]);
  }
  return p;
}

std::array<double, kForceArrayChannels> Reader::read_rate() const noexcept {
  std::array<double, kForceArrayChannels> r{};
  for (int i = 0; i < kForceArrayChannels; ++i) {
    r[i] = counts_to_units(area_.load_signed(offset::kRateData + static_cast<std::uint32_t>(i)),
                           full_scale_[i]);
  }
  return r;
}

Wrench Reader::read_offsets() const noexcept {
  Wrench o;
  for (int i = 0; i < kAxes; ++i) {
    o[i] = counts_to_units(area_.load_signed(offset::kOffsets + static_cast<std::uint32_t>(i)),
                           full_scale_[i]);
  }
  return o;
}

bool Reader::begin_command(std::uint16_t code) noexcept {
  if (area_.load_acquire(offset::kCommandWord0) != 0) return false;
  area_.store_release(offset::kCommandWord0, code);
  return true;
}

std::optional<CommandStatus> Reader::poll_command() const noexcept {
  const auto word = static_cast<std::int16_t>(area_.load_acquire(offset::kCommandWord0));
  if (word == 0) return CommandStatus::kDone;
  if (word < 0) return CommandStatus::kRejected;
  return std::nullopt;
}

CommandStatus Reader::command(std::uint16_t code, rt::Clock& clock, rt::Nanos timeout) noexcept {
  if (!begin_command(code)) return CommandStatus::kBusy;
  const rt::Nanos deadline = clock.now() + timeout;
  for (;;) {
    if (const auto status = poll_command()) {
      if (*status == CommandStatus::kRejected) area_.store_release(offset::kCommandWord0, 0);
      return *status;
    }
    const rt::Nanos now = clock.now();
    if (now >= deadline) return CommandStatus::kTimeout;
    if (!clock.sleep_until(std::min(deadline, now + kCommandPoll))) return CommandStatus::kTimeout;
  }
}

CommandStatus Reader::reset_offsets(rt::Clock& clock, rt::Nanos timeout) noexcept {
  return command(command_code(Command::kResetOffsets), clock, timeout);
}

CommandStatus Reader::set_offsets(const Wrench& offsets, rt::Clock& clock,
                                  rt::Nanos timeout) noexcept {
  if (area_.load_acquire(offset::kCommandWord0) != 0) return CommandStatus::kBusy;
  for (int i = 0; i < kAxes; ++i) {
    area_.store_signed(offset::kOffsets + static_cast<std::uint32_t>(i),
                       units_to_counts(offsets[i], full_scale_[i]));
  }
  return command(command_code(Command::kSetOffsets), clock, timeout);
}

CommandStatus Reader::use_offset_set(int n, rt::Clock& clock, rt::Nanos timeout) noexcept {
  if (n < 0 || n > 15) return CommandStatus::kRejected;
  return command(command_code(Command::kUseOffsetSet, n), clock, timeout);
}

bool Reader::write_transform(int n, const Link* links, int count) noexcept {
  if (n < 0 || n > 15 || count < 0 || count > kMaxLinks) return false;
  const std::uint32_t at = offset::transform(n);
  for (int i = 0; i < kMaxLinks; ++i) {
    const Link link = i < count ? links[i] : Link{};
    const auto words = encode_link(link);
    area_.store(at + 2u * static_cast<std::uint32_t>(i), words[0]);
    area_.store(at + 2u * static_cast<std::uint32_t>(i) + 1u, words[1]);
  }
  return true;
}

CommandStatus Reader::use_transform(int n, rt::Clock& clock, rt::Nanos timeout) noexcept {
  if (n < 0 || n > 15) return CommandStatus::kRejected;
  return command(command_code(Command::kUseTransform, n), clock, timeout);
}

CommandStatus Reader::set_full_scales(const std::array<double, kForceArrayChannels>& full_scale,
                                      rt::Clock& clock, rt::Nanos timeout) noexcept {
  if (area_.load_acquire(offset::kCommandWord0) != 0) return CommandStatus::kBusy;
  for (int i = 0; i < kForceArrayChannels; ++i) {
    const double v = std::clamp(std::round(full_scale[i]), 0.0, 65535.0);
    area_.store(offset::kFullScale + static_cast<std::uint32_t>(i), static_cast<std::uint16_t>(v));
  }
  const CommandStatus status = command(command_code(Command::kSetFullScales), clock, timeout);
  refresh_full_scales();
  return status;
}

CommandStatus Reader::reset_peaks(rt::Clock& clock, rt::Nanos timeout) noexcept {
  return command(command_code(Command::kResetPeaks), clock, timeout);
}

}  // namespace rac::jr3
