#pragma once
// The one grammar for fault injection, shared by `rac campaign --inject SPEC` and the
// console's `inject SPEC`:
//
//   SPEC  := KIND '@' WHERE [ ':' ARG ]
//   WHERE := KEY '=' N { ',' KEY '=' N }      KEY: cycle | insertion | step  (N >= 0 integer)
//   ARG   := NUMBER UNIT | AXIS                UNIT: ms | lb ; AXIS: fx fy fz mx my mz
//
//   KIND            WHERE               ARG     effect
//   alter-stall     cycle               ms      host stalls its reply on that ALTER cycle
//   alter-squeeze   cycle               ms      VAL shortens that cycle's deadline
//   frame-corrupt   cycle               -       VAL corrupts that request's checksum
//   garbage         cycle               -       VAL sends garbage bytes before that request
//   drop-request    cycle               -       VAL skips that request
//   line-break      insertion,step      -       the ALTER line is closed
//   val-silent      insertion,step      -       VAL stops sending requests
//   sensor-freeze   insertion,step      ms      the JR3 DSP stops updating for that long
//   saturate        insertion,step      axis    a JR3 channel is driven into saturation
//   drift           insertion           lb      the sensor's offset drifts by that much
//   nnc-stall       insertion,step      ms      the NNC worker stalls before predicting
//
// Cycles count ALTER requests from the start of the campaign (1-based); insertions and
// steps are 1-based as the report numbers them. alter-stall acts in real time: on the
// lock-step simulated clock the simulator does not charge the host's turnaround, so use it
// with --clock real.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rac::cell {

enum class FaultKind : std::uint8_t {
  kAlterStall,
  kAlterSqueeze,
  kFrameCorrupt,
  kGarbage,
  kDropRequest,
  kLineBreak,
  kValSilent,
  kSensorFreeze,
  kSaturate,
  kDrift,
  kNncStall,
};

std::string_view to_string(FaultKind kind) noexcept;

/// A bad spec; what() says which part is wrong and why.
class InjectSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct InjectSpec {
  FaultKind kind{};
  std::optional<std::uint64_t> cycle;
  std::optional<std::uint64_t> insertion;
  std::optional<std::uint64_t> step;
  std::optional<double> millis;  // ARG with unit ms
  std::optional<double> pounds;  // ARG with unit lb
  std::optional<int> axis;       // ARG as an axis: 0..5 = fx fy fz mx my mz
  std::string text;              // the spec as given
};

/// Parses and validates one spec. @throw InjectSpecError naming the problem.
InjectSpec parse_inject_spec(std::string_view spec);

}  // namespace rac::cell
