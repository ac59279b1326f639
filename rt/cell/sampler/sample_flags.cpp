#include <array>
#include <cstdio>

#include "rt/cell/sampler/wrench_sample.hpp"

namespace rac::cell {
namespace {

struct FlagName {
  std::uint32_t bit;
  const char* word;  // sample_flag_words(): an identifier
  const char* text;  // describe_sample_flags(): for people
};

// Stale first with the counter that stopped (the JR3's sample counter count1, or count_x,
// the DSP's idle-pass watchdog), then the other live conditions, then the latches.
constexpr std::array<FlagName, 12> kFlagNames{{
    {sample_flag::kStale, "stale", "stale"},
    {sample_flag::kCount1Stopped, "count1_stopped", "count1 stopped"},
    {sample_flag::kCountXStopped, "count_x_stopped", "count_x stopped"},
    {sample_flag::kSaturated, "saturated", "saturated"},
    {sample_flag::kDspError, "dsp_error", "dsp_error"},
    {sample_flag::kOverForceNow, "over_limit_now", "over_limit_now"},
    {sample_flag::kNearSaturation, "near_saturation", "near_saturation"},
    {sample_flag::kReadFailed, "read_failed", "read_failed"},
    {sample_flag::kTaring, "taring", "taring"},
    {sample_flag::kNewData, "new_data", "new_data"},
    {sample_flag::kSensorFault, "sensor_fault_latched", "sensor_fault (latched)"},
    {sample_flag::kOverForceLimit, "force_limit_latched", "force_limit (latched)"},
}};
constexpr std::size_t kStaleEntries = 3;  // stale, count1 stopped, count_x stopped

std::uint32_t known_flags() {
  std::uint32_t known = 0;
  for (const auto& f : kFlagNames) known |= f.bit;
  return known;
}

std::string unknown_bits(std::uint32_t flags) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "unknown_0x%x", flags & ~known_flags());
  return buf;
}

}  // namespace

std::vector<std::string> sample_flag_words(std::uint32_t flags) {
  std::vector<std::string> out;
  for (const auto& f : kFlagNames) {
    if ((flags & f.bit) != 0) out.emplace_back(f.word);
  }
  if ((flags & ~known_flags()) != 0) out.push_back(unknown_bits(flags));
  return out;
}

std::string describe_sample_flags(std::uint32_t flags) {
  std::string out;
  // "stale (count1 stopped, count_x stopped)": the stopped counters qualify the staleness.
  std::string which;
  for (std::size_t k = 1; k < kStaleEntries; ++k) {
    if ((flags & kFlagNames[k].bit) != 0)
      which += (which.empty() ? "" : ", ") + std::string(kFlagNames[k].text);
  }
  if ((flags & sample_flag::kStale) != 0) out = "stale";
  if (!which.empty()) out += out.empty() ? which : " (" + which + ")";
  for (std::size_t k = kStaleEntries; k < kFlagNames.size(); ++k) {
    if ((flags & kFlagNames[k].bit) == 0) continue;
    if (!out.empty()) out += " + ";
    out += kFlagNames[k].text;
  }
  if ((flags & ~known_flags()) != 0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%sunknown 0x%x", out.empty() ? "" : " + ",
                  flags & ~known_flags());
    out += buf;
  }
  return out.empty() ? "none" : out;
}

}  // namespace rac::cell
