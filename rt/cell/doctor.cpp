#include "rt/cell/doctor.hpp"

#include "rt/core/rt_capability.hpp"

namespace rac::cell {

int run_doctor(std::ostream& out) {
  const rt::Capabilities caps = rt::probe_capabilities();
  for (const auto& line : caps.lines) out << line.key << ": " << line.value << "\n";
  int shortfalls = 0;
  for (const auto& line : caps.lines) shortfalls += !line.advice.empty();
  out << "shortfalls: " << shortfalls << "\n";
  for (const auto& line : caps.lines) {
    if (!line.advice.empty()) out << "advice." << line.key << ": " << line.advice << "\n";
  }
  return 0;
}

}  // namespace rac::cell
