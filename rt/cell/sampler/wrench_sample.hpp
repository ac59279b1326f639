#pragma once
// What the 8 kHz sampler publishes: one WrenchSample per cycle, into the telemetry ring and
// the "latest" mailbox (sampler.hpp). Trivially copyable (the mailbox copies it on an RT
// thread), so the wrench is stored as an array; wrench() gives the Eigen view.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "io/jr3/memory_map.hpp"
#include "rt/core/clock.hpp"

namespace rac::cell {

/// Bits of WrenchSample::flags.
namespace sample_flag {
constexpr std::uint32_t kSaturated = 1u << 0;       // a DSP saturation error bit is set (live)
constexpr std::uint32_t kNearSaturation = 1u << 1;  // a DSP near-saturation warning (live)
constexpr std::uint32_t kOverForceLimit = 1u << 2;  // LATCHED: a component reached its limit
constexpr std::uint32_t kStale = 1u << 3;           // count1 or count_x stopped (live)
constexpr std::uint32_t kDspError = 1u << 4;        // watchdog/memory/CRC/sensor-change (live)
constexpr std::uint32_t kSensorFault = 1u << 5;     // LATCHED: stale, DSP error or saturation
constexpr std::uint32_t kReadFailed = 1u << 6;      // every read attempt was torn this cycle
constexpr std::uint32_t kNewData = 1u << 7;         // count1 advanced since the last cycle
constexpr std::uint32_t kTaring = 1u << 8;          // a host-side tare is averaging
constexpr std::uint32_t kOverForceNow = 1u << 9;    // this sample itself is over a limit (live)
constexpr std::uint32_t kCount1Stopped = 1u << 10;  // with kStale: count1 did not advance
constexpr std::uint32_t kCountXStopped = 1u << 11;  // with kStale: count_x (DSP idle) did not
/// Flags that mean the reading must not be trusted for learning. A torn read (kReadFailed) is
/// not one of them: the sample then carries the last good reading, as a cycle without new data
/// does, and a run of failed reads becomes kStale after stale_cycles. (On a loaded machine the
/// simulated DSP is preempted mid-update now and then; one such cycle must not void a pattern.)
constexpr std::uint32_t kUntrusted = kSaturated | kStale | kDspError | kSensorFault;
}  // namespace sample_flag

/// The flags in words, most telling first: "stale (count1 stopped) + sensor_fault (latched)"
/// ("none" for 0). For logs and reports: a trip's value is a flags word, not a count.
std::string describe_sample_flags(std::uint32_t flags);
/// The set flags as identifiers, in the same order: {"stale", "count1_stopped",
/// "sensor_fault_latched"} ({} for 0; an unassigned bit as "unknown_0x..."). For reports.
std::vector<std::string> sample_flag_words(std::uint32_t flags);

struct WrenchSample {
  std::uint64_t seq = 0;      // sampler cycle number, from 0
  rt::Nanos t = 0;            // cycle time on the sampler's clock [ns]
  std::array<double, 6> w{};  // host-compensated wrench: fx fy fz [lb], mx my mz [lb·in]
  std::uint16_t count1 = 0;   // DSP count1 of the reading
  std::uint32_t flags = 0;    // sample_flag bits
  /// The DSP's raw ADC words (fx..mz) of the reading count1: its input, before decoupling,
  /// offsets and filters. A recording keeps them (rt/cell/recording) because they are what
  /// a replay must feed the DSP for the filtered `w` to come out the same, bit for bit.
  std::array<std::int16_t, 6> raw{};

  [[nodiscard]] jr3::Wrench wrench() const noexcept {
    return Eigen::Map<const jr3::Wrench>(w.data());
  }
  [[nodiscard]] bool has(std::uint32_t flag) const noexcept { return (flags & flag) != 0; }
};

}  // namespace rac::cell
