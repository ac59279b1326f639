#include "io/sim/probe_command.hpp"

#include <charconv>
#include <cmath>
#include <iomanip>

#include "io/sim/config_error.hpp"

namespace rac::sim {

Pose6 parse_pose(const std::string& text) {
  static const char* const kNames[6] = {"x", "y", "z", "rx", "ry", "rz"};
  double values[6];
  std::size_t start = 0;
  for (int k = 0; k < 6; ++k) {
    const std::size_t comma = text.find(',', start);
    const bool last = k == 5;
    if ((comma == std::string::npos) != last) {
      throw ConfigError("--pose \"" + text +
                        "\": expected 6 comma-separated numbers x,y,z,rx,ry,rz");
    }
    const std::string field = text.substr(start, last ? std::string::npos : comma - start);
    const char* begin = field.data();
    const char* end = begin + field.size();
    const auto [ptr, ec] = std::from_chars(begin, end, values[k]);
    if (ec != std::errc() || ptr != end || !std::isfinite(values[k])) {
      throw ConfigError("--pose \"" + text + "\": field " + kNames[k] + " = \"" + field +
                        "\" is not a finite number");
    }
    start = comma + 1;
  }
  return {values[0], values[1], values[2], values[3], values[4], values[5]};
}

void print_probe(const ContactResult& r, std::ostream& out) {
  const auto line = [&out](const char* key, double value) {
    // Bare numbers; -0 printed as 0 so that a sign is always physical.
    out << key << '=' << std::fixed << std::setprecision(4) << (value == 0.0 ? 0.0 : value + 0.0)
        << '\n';
  };
  line("fx", r.wrench.fx());
  line("fy", r.wrench.fy());
  line("fz", r.wrench.fz());
  line("mx", r.wrench.mx());
  line("my", r.wrench.my());
  line("mz", r.wrench.mz());
  out << "state=" << to_string(r.state) << '\n';
  line("depth_mm", r.depth_mm);
  line("ax", r.actual.x_mm);
  line("ay", r.actual.y_mm);
  line("az", r.actual.z_mm);
  line("arx", r.actual.rx_deg);
  line("ary", r.actual.ry_deg);
  line("arz", r.actual.rz_deg);
  out << "contacts=" << r.contacts << '\n';
  out << "converged=" << (r.converged ? 1 : 0) << '\n';
}

}  // namespace rac::sim
