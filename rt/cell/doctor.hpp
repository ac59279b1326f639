#pragma once
// `rac doctor`: prints the machine's real-time capabilities, one `key: value` line each,
// then what to change for each shortfall. It reports; it does not judge.
#include <ostream>

namespace rac::cell {

/// Writes the report; returns the process exit code (0 whatever it finds).
int run_doctor(std::ostream& out);

}  // namespace rac::cell
