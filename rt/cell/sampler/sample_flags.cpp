#include <array>
#include <cstdio>
#include <utility>

#include "rt/cell/sampler/wrench_sample.hpp"

namespace rac::cell {

std::string describe_sample_flags(std::uint32_t flags) {
  using namespace sample_flag;
  // Stale first with the counter that stopped (the JR3's sample counter count1, or count_x,
  // the DSP's idle-pass watchdog), then the other live conditions, then the latches.
  static constexpr std::array<std::pair<std::uint32_t, const char*>, 9> kWords{{
      {kSaturated, "saturated"},
      {kDspError, "dsp_error"},
      {kOverForceNow, "over_limit_now"},
      {kNearSaturation, "near_saturation"},
      {kReadFailed, "read_failed"},
      {kTaring, "taring"},
      {kNewData, "new_data"},
      {kSensorFault, "sensor_fault (latched)"},
      {kOverForceLimit, "force_limit (latched)"},
  }};
  std::string out;
  std::uint32_t known = kStale | kCount1Stopped | kCountXStopped;
  if ((flags & (kStale | kCount1Stopped | kCountXStopped)) != 0) {
    std::string which;
    if ((flags & kCount1Stopped) != 0) which = "count1 stopped";
    if ((flags & kCountXStopped) != 0)
      which += std::string(which.empty() ? "" : ", ") + "count_x stopped";
    out = (flags & kStale) != 0 ? "stale" : "";
    if (!which.empty()) out += out.empty() ? which : " (" + which + ")";
  }
  for (const auto& [bit, word] : kWords) {
    known |= bit;
    if ((flags & bit) == 0) continue;
    if (!out.empty()) out += " + ";
    out += word;
  }
  if ((flags & ~known) != 0) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%sunknown 0x%x", out.empty() ? "" : " + ", flags & ~known);
    out += buf;
  }
  return out.empty() ? "none" : out;
}

}  // namespace rac::cell
