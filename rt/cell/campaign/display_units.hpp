#pragma once
// Units for tables and plots: the cell's own (lb, lb·in, as the JR3 and the original cell
// report them) or SI (N, N·m, as libfranka and ROS users expect). Reports and traces stay in
// lb and lb·in; only what is shown converts.
#include <string>

namespace rac::cell {

enum class DisplayUnits { kImperial, kSi };

inline constexpr double kNewtonPerPound = 4.4482216152605;
inline constexpr double kNewtonMetrePerPoundInch = 0.1129848290276167;

/// The word given to --units ("lb" or "si"; the command line checks it).
[[nodiscard]] inline DisplayUnits parse_units(const std::string& word) {
  return word == "si" ? DisplayUnits::kSi : DisplayUnits::kImperial;
}
[[nodiscard]] inline double force_in(DisplayUnits u, double lb) {
  return u == DisplayUnits::kSi ? lb * kNewtonPerPound : lb;
}
[[nodiscard]] inline double moment_in(DisplayUnits u, double lbin) {
  return u == DisplayUnits::kSi ? lbin * kNewtonMetrePerPoundInch : lbin;
}
[[nodiscard]] inline const char* force_unit(DisplayUnits u) {
  return u == DisplayUnits::kSi ? "N" : "lb";
}
[[nodiscard]] inline const char* moment_unit(DisplayUnits u) {
  return u == DisplayUnits::kSi ? "N m" : "lb in";
}

}  // namespace rac::cell
