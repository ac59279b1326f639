#pragma once
// `rac doctor`: prints the machine's real-time capabilities, one `key: value` line each,
// then what each of the cell's threads gets here (a short-lived trial thread per placement in
// rac.toml's [threads], the simulator's own included: CPU, policy, priority as the kernel
// reports them), then what to change for each shortfall. It reports; it does not judge.
#include <ostream>

namespace rac::cell {

/// Writes the report; returns the process exit code (0 whatever it finds).
int run_doctor(std::ostream& out);

}  // namespace rac::cell
