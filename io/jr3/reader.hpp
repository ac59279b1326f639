#pragma once
// rac::jr3::Reader: the host side of the JR3 data area, the same code for the simulated DSP
// (POSIX shm) and the card (PCI resource through sysfs); see mapping.hpp for both mappings.
//
// Consistent reads: the DSP may update a filter while the host reads its six words. Like the
// card's documentation suggests, read_filter() reads count1 before and after the channels and
// retries when it changed; it also checks the emulator's update sequence word (memory_map.hpp
// offset::kEmulatorUpdateSeq, 0 on the card), which catches an emulator pre-empted in the
// middle of writing a sample. After `max_retries` torn attempts it gives up for this cycle.
//
// Scaling: counts · full_scale / 16384 → lb and lb·in. The full scales are cached (read at
// construction and by refresh_full_scales(), which the full-scale command calls for you).
//
// Thread rule: one thread uses a Reader (the sampler's, or a test's). The read_* functions are
// RT safe (no allocation, no lock, no syscall; a bounded number of word loads). The command_*
// functions block (they wait for the DSP's acknowledgement on a rac::rt::Clock) and are for
// setup or the non-RT threads only, never inside a sampler cycle.
#include <array>
#include <cstdint>
#include <optional>

#include "io/jr3/data_area.hpp"
#include "io/jr3/memory_map.hpp"
#include "io/jr3/transform.hpp"
#include "rt/core/clock.hpp"

namespace rac::jr3 {

/// One consistent reading of a filter.
struct FilterReading {
  Wrench wrench = Wrench::Zero();  // fx fy fz [lb], mx my mz [lb·in]
  double v1 = 0;                   // force vector magnitude [lb]
  double v2 = 0;                   // moment vector magnitude [lb·in]
  std::uint16_t count1 = 0;        // count1 the reading belongs to
  std::uint16_t retries = 0;       // torn attempts before this one
  /// The raw ADC words (raw_channels 1..6: fx..mz) of the same sample: the DSP's input, read in
  /// the same consistent attempt (a recording keeps them so that a replay is exact).
  std::array<std::int16_t, kAxes> raw{};
};

/// Min and max peaks of the 8 words at peak_address, scaled with the filter full scales.
struct PeakReading {
  std::array<double, kForceArrayChannels> min{};
  std::array<double, kForceArrayChannels> max{};
};

/// How a command ended.
enum class CommandStatus : std::uint8_t {
  kDone,      // the DSP wrote 0
  kRejected,  // the DSP wrote a negative value (bad argument, full scale out of range, ...)
  kTimeout,   // no acknowledgement within the timeout; the word is left as it is
  kBusy,      // a previous command is still pending (command_word0 != 0); nothing written
};
const char* to_string(CommandStatus status) noexcept;

class Reader {
 public:
  /// Default acknowledgement timeout: 80 DSP samples (10 ms); the emulator answers within one
  /// sample, the card within a few.
  static constexpr rt::Nanos kDefaultCommandTimeout = 10 * rt::kNanosPerMilli;
  /// Poll interval while waiting for an acknowledgement: one 8 kHz sample.
  static constexpr rt::Nanos kCommandPoll = 125 * rt::kNanosPerMicro;

  /// @param max_retries  torn attempts tolerated per read (>= 0).
  explicit Reader(DataArea area, int max_retries = 8) noexcept;

  // ---- RT-safe reads ----
  /// Filter k (0 = decoupled unfiltered, 1..6 = 500 .. 0.48 Hz). @return false (and `out`
  /// untouched) when every attempt was torn, or k is out of range.
  [[nodiscard]] bool read_filter(int k, FilterReading& out) noexcept;
  [[nodiscard]] std::optional<FilterReading> read_filter(int k) noexcept;
  [[nodiscard]] std::uint16_t count(int k) const noexcept {
    return area_.load_acquire(offset::count(k));
  }
  [[nodiscard]] std::uint16_t count_x() const noexcept { return area_.load(offset::kCountX); }
  [[nodiscard]] std::uint16_t warnings() const noexcept { return area_.load(offset::kWarnings); }
  [[nodiscard]] std::uint16_t errors() const noexcept { return area_.load(offset::kErrors); }
  [[nodiscard]] std::uint16_t threshold_bits() const noexcept {
    return area_.load(offset::kThresholdBits);
  }
  [[nodiscard]] PeakReading read_peaks() const noexcept;
  /// rate_data (8 words) scaled with the filter full scales: change per rate_divisor samples.
  [[nodiscard]] std::array<double, kForceArrayChannels> read_rate() const noexcept;
  [[nodiscard]] const std::array<double, kForceArrayChannels>& full_scales() const noexcept {
    return full_scale_;
  }
  /// Re-reads the full_scale words (after the DSP changed them). RT safe.
  void refresh_full_scales() noexcept;
  /// Torn attempts over the reader's life, and reads that gave up.
  [[nodiscard]] std::uint64_t torn_attempts() const noexcept { return torn_attempts_; }
  [[nodiscard]] std::uint64_t failed_reads() const noexcept { return failed_reads_; }
  [[nodiscard]] const DataArea& area() const noexcept { return area_; }

  // ---- commands (blocking; not RT) ----
  /// Writes `code` into command_word0 and waits on `clock` (polling every kCommandPoll) until
  /// the DSP acknowledges or `timeout` passes. A rejected command's word is cleared so the
  /// next one can be written; after a timeout the word is left (the DSP may still answer) and
  /// the next command returns kBusy until it does. Never throws.
  CommandStatus command(std::uint16_t code, rt::Clock& clock,
                        rt::Nanos timeout = kDefaultCommandTimeout) noexcept;
  /// Non-blocking halves of command(): begin() writes the word unless one is pending;
  /// poll() says how it ended, or nullopt while the DSP has not answered.
  [[nodiscard]] bool begin_command(std::uint16_t code) noexcept;
  [[nodiscard]] std::optional<CommandStatus> poll_command() const noexcept;

  /// Tare: the DSP takes its current reading as offsets, so the filters read 0.
  CommandStatus reset_offsets(rt::Clock& clock,
                              rt::Nanos timeout = kDefaultCommandTimeout) noexcept;
  /// Writes offsets [lb, lb·in] (sensor frame) and makes the DSP take them.
  CommandStatus set_offsets(const Wrench& offsets, rt::Clock& clock,
                            rt::Nanos timeout = kDefaultCommandTimeout) noexcept;
  [[nodiscard]] Wrench read_offsets() const noexcept;
  CommandStatus use_offset_set(int n, rt::Clock& clock,
                               rt::Nanos timeout = kDefaultCommandTimeout) noexcept;
  /// Writes transform n's links (at most 8; an end link is added when fewer) without using it.
  /// @return false when n is out of 0..15 or there are more than 8 links.
  [[nodiscard]] bool write_transform(int n, const Link* links, int count) noexcept;
  CommandStatus use_transform(int n, rt::Clock& clock,
                              rt::Nanos timeout = kDefaultCommandTimeout) noexcept;
  /// Writes full scales (fx..mz, v1, v2; whole lb / lb·in) and makes the DSP take them; the
  /// cache is refreshed whatever the answer (a rejected set leaves the old scales).
  CommandStatus set_full_scales(const std::array<double, kForceArrayChannels>& full_scale,
                                rt::Clock& clock,
                                rt::Nanos timeout = kDefaultCommandTimeout) noexcept;
  CommandStatus reset_peaks(rt::Clock& clock, rt::Nanos timeout = kDefaultCommandTimeout) noexcept;

 private:
  DataArea area_;
  int max_retries_;
  std::array<double, kForceArrayChannels> full_scale_{};
  std::uint64_t torn_attempts_ = 0;
  std::uint64_t failed_reads_ = 0;
};

}  // namespace rac::jr3
