#pragma once
// rac::jr3::DspEmulator: what the JR3 receiver's DSP does, one 8 kHz sample at a time, on any
// mapped data area (POSIX shm for jr3sim, the simulated cell's own memory, or a test buffer).
//
// Per sample (step): faults are added to the raw input, the raw ADC words and saturation
// bits are set, the input is decoupled (6×6 matrix), the current offsets removed, the current
// transform applied (the result is filter[0]), the six-stage filter cascade advances
// (filter_chain.hpp), vector magnitudes v1/v2 are written per filter, then peaks, rate data,
// threshold bits, warnings, errors, count1..count6 and count_x; finally a pending command
// word is executed and acknowledged (0 = done, 0xFFFF = -1 = rejected).
//
// Emulation choices the card does not document (memory_map.hpp holds the addresses):
//  - raw ADC model: raw_data = raw / default_FS · 16384 for channels 1..6 (fx..mz); so the ADC
//    rails (±32767) are ±2 default full scales. Saturation: |raw_data| >= sat_value; near
//    saturation: |raw_data| >= near_sat_value. A saturated channel's data is clipped there.
//  - offsets are in the sensor frame, removed before the transform; "reset offsets" tares to
//    the current filter[2] (125 Hz) output so the noise of filter[0] does not go into the bias;
//    the cascade is shifted so the change shows at once (FilterChain::shift).
//  - v1 = |(fx, fy, fz)| over the force axes selected in vect_axes bits 0..2, v2 = |(mx, my,
//    mz)| over bits 3..5, each scaled by full_scale v1/v2.
//  - peaks: min/max of the 8 words at peak_address, updated every sample.
//  - rate: every rate_divisor samples, rate_data[i] = word(rate_address + i) minus its value
//    rate_divisor samples ago (0 = off).
//  - thresholds: load_envelopes[0] is monitored (the envelope-select command is not public):
//    GE thresholds set bit_pattern when data >= threshold, LE ones when data <= threshold;
//    latch_bits stay set until the host writes threshold_bits.
//  - publication: the update sequence word (offset::kEmulatorUpdateSeq) is odd while a sample
//    is written, then count1 and the sequence word are released (see reader.hpp).
//
// Thread rule: one thread calls step() and the fault controls (between steps). Other threads
// and processes only read the data area and write command words, as the host does on the
// card. RT safe after construction: no allocation, no lock, no syscall.
#include <array>
#include <cstdint>

#include "io/jr3/data_area.hpp"
#include "io/jr3/filter_chain.hpp"
#include "io/jr3/memory_map.hpp"
#include "io/jr3/sensor_faults.hpp"

namespace rac::jr3 {

/// The sensor's identity and defaults (100M40 on the RAC cell; all configurable).
struct DspConfig {
  WrenchMatrix decoupling = WrenchMatrix::Identity();
  /// full scales fx fy fz [lb], mx my mz [lb·in], v1 [lb], v2 [lb·in].
  std::array<double, kForceArrayChannels> default_full_scale{25, 25, 50, 50, 50, 50, 50, 100};
  /// The range "set full scales" accepts, per channel.
  std::array<double, kForceArrayChannels> min_full_scale{5, 5, 10, 10, 10, 10, 10, 20};
  std::array<double, kForceArrayChannels> max_full_scale{50, 50, 100, 100, 100, 100, 100, 200};
  std::uint16_t near_sat_value = 0x6000;  // raw counts (1.5 default full scales)
  std::uint16_t sat_value = 0x7F00;       // raw counts (~2 default full scales)
  std::uint16_t serial_no = 1234;
  std::uint16_t model_no = 10040;  // "100M40"
  std::uint32_t noise_seed = 1;
};

class DspEmulator {
 public:
  /// Initialises the data area as the DSP does at power-up (identity, full scales, offsets 0,
  /// transform 0 empty, peak address filter[0], counters 0). The area must stay mapped for
  /// the emulator's lifetime. Not RT (construction only).
  explicit DspEmulator(DataArea area, const DspConfig& config = {});

  /// One 8 kHz sample: `raw` is the sensor's coupled reading, expressed in lb and lb·in (for a
  /// physical wrench w and a non-identity decoupling D, feed D⁻¹ w). RT safe, noexcept.
  void step(const Wrench& raw) noexcept;

  // ---- fault controls (same thread as step) ----
  /// Frozen: step() does nothing at all (count_x and every counter stop, commands wait).
  void set_frozen(bool frozen) noexcept { frozen_ = frozen; }
  /// Bits OR'ed into the errors word every sample (error::kWatchdog, ...); 0 clears.
  void set_injected_errors(std::uint16_t bits) noexcept { injected_errors_ = bits; }
  /// Processes only every `divisor`-th step (count_x still counts every one: the DSP is alive
  /// but slow). 1 = normal.
  void set_slow_down(std::uint32_t divisor) noexcept { slow_down_ = divisor == 0 ? 1 : divisor; }
  /// Ignores command words (they are neither executed nor acknowledged) while set.
  void set_commands_ignored(bool ignored) noexcept { commands_ignored_ = ignored; }
  SensorFaults& faults() noexcept { return faults_; }

  // ---- observation (same thread as step) ----
  /// Samples processed (count1 without its 16-bit wrap).
  [[nodiscard]] std::uint64_t samples() const noexcept { return chain_.samples(); }
  /// Steps called (count_x without its wrap).
  [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }
  [[nodiscard]] const DataArea& area() const noexcept { return area_; }
  /// The current full scales (after "set full scales").
  [[nodiscard]] const std::array<double, kForceArrayChannels>& full_scale() const noexcept {
    return full_scale_;
  }

 private:
  void initialise_area() noexcept;
  void process(const Wrench& raw) noexcept;
  Wrench write_raw(const Wrench& raw, std::uint16_t& warnings, std::uint16_t& errors) noexcept;
  void write_force_array(std::uint32_t at, const Channels& data) noexcept;
  void update_peaks() noexcept;
  void update_rate() noexcept;
  void update_thresholds() noexcept;
  // commands (dsp_commands.cpp)
  void handle_command() noexcept;
  bool use_transform(int n) noexcept;
  bool use_offset_set(int n) noexcept;
  bool take_offsets() noexcept;
  bool reset_offsets() noexcept;
  bool take_full_scales() noexcept;
  bool reset_peaks() noexcept;
  void write_offsets() noexcept;
  void republish_filters() noexcept;
  void set_offsets(const Wrench& sensor_frame) noexcept;

  DataArea area_;
  DspConfig config_;
  FilterChain chain_;
  SensorFaults faults_;
  std::array<double, kForceArrayChannels> full_scale_{};
  WrenchMatrix transform_ = WrenchMatrix::Identity();
  WrenchMatrix transform_inverse_ = WrenchMatrix::Identity();
  std::array<Wrench, 16> offset_sets_{};
  int offset_set_ = 0;
  Channels filter0_ = Channels::Zero();
  std::array<std::int16_t, kForceArrayChannels> rate_base_{};
  std::uint64_t steps_ = 0;
  std::uint16_t update_seq_ = 0;
  std::uint16_t injected_errors_ = 0;
  std::uint32_t slow_down_ = 1;
  bool frozen_ = false;
  bool commands_ignored_ = false;
};

}  // namespace rac::jr3
