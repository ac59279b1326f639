#pragma once
// Fault injection for the simulated VAL II controller, keyed by ALTER cycle.
//
// Cycles are numbered within an ALTER session: the first request after the handshake is
// cycle 1 (a repeated request is a cycle of its own). Specification syntax, shared by the
// command line (--fault, repeatable) and the run-time command "FAULT <spec>":
//
//   squeeze@N:MS    cycle N's deadline is MS ms earlier (t0 + period - MS)
//   drop@N          cycle N's request is not sent (lost on the line)
//   badcheck@N      cycle N's request goes out with a wrong check byte
//   garbage@N:K     K bytes of line noise (never 0xFF) just before cycle N's request
//   truncate@N      only the first half of cycle N's request frame is sent
//   oversize@N:K    a well-formed frame of K data bytes (default 10240) before cycle N's request
//   break@N         the ALTER line is closed at cycle N's start (the pty hangs up)
//   silent@N        from cycle N on VAL sends no more requests (and never aborts)
//   joint@N         the program attempts a joint motion at cycle N: abort "joint motion"
//   estop@N         e-stop at cycle N: abort "e-stop"
//
// At run time N may be written +K: K cycles after the current one. Junk bytes (garbage,
// oversize) are written in one burst without wire-time pacing, so they do not shift the
// request that follows.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rac::val {

enum class FaultKind : std::uint8_t {
  kSqueeze,
  kDrop,
  kBadCheck,
  kGarbage,
  kTruncate,
  kOversize,
  kBreak,
  kSilent,
  kJoint,
  kEStop,
};

struct Fault {
  FaultKind kind = FaultKind::kDrop;
  std::uint64_t cycle = 0;  // session cycle, 1-based
  double arg = 0;           // ms (squeeze), bytes (garbage, oversize)
};

/// Parses one specification. `current_cycle` resolves "+K".
/// @throw ConfigError naming the specification and what is wrong with it.
Fault parse_fault(std::string_view spec, std::uint64_t current_cycle = 0);
/// "squeeze@12:20" (the inverse of parse_fault).
std::string to_string(const Fault& fault);

/// The faults planned so far. Not RT (a vector); the simulator is not the host's RT side.
class FaultPlan {
 public:
  void add(const Fault& f) { faults_.push_back(f); }
  void clear() noexcept { faults_.clear(); }
  /// The fault of `kind` planned for `cycle`, or nullptr.
  [[nodiscard]] const Fault* find(FaultKind kind, std::uint64_t cycle) const noexcept;
  /// True when a silent@N with N <= cycle is planned.
  [[nodiscard]] bool silent_at(std::uint64_t cycle) const noexcept;
  [[nodiscard]] const std::vector<Fault>& all() const noexcept { return faults_; }

 private:
  std::vector<Fault> faults_;
};

}  // namespace rac::val
