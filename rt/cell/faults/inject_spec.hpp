#pragma once
// The one grammar for fault injection, shared by `rac campaign --inject SPEC` and the
// console's `inject SPEC`:
//
//   SPEC  := KIND '@' WHERE [ ':' ARG ]
//   WHERE := KEY '=' N { ',' KEY '=' N }      KEY: cycle | insertion | step | count  (N >= 1)
//   ARG   := NUMBER UNIT | AXIS                UNIT: ms | lb ; AXIS: fx fy fz mx my mz
//
//   KIND            WHERE               ARG     effect
//   alter-stall     cycle               ms      host stalls its reply on that ALTER cycle
//   alter-squeeze   cycle               ms      VAL shortens that cycle's deadline
//   frame-corrupt   cycle               -       VAL corrupts that request's checksum
//   garbage         cycle               -       VAL sends 64 garbage bytes before that request
//   drop-request    cycle               -       VAL skips that request
//   val-estop       cycle               -       VAL's e-stop: VAL aborts ALTER with "e-stop"
//   oversize-frame  cycle               -       VAL sends a 10240-byte frame before that request
//   line-break      insertion,step      -       the ALTER line is closed
//   val-silent      insertion,step      -       VAL stops sending requests (that session)
//   sensor-freeze   insertion,step      ms      the JR3 DSP stops updating for that long
//   saturate        insertion,step      axis    a JR3 channel is held at its ADC rail, with its
//                                               saturation error bit, for 100 ms (a burst)
//   drift           insertion           lb      the sensor's fz offset moves by that much
//   nnc-stall       insertion,step      ms      the NNC worker stalls before predicting
//
// count=N (a streak) repeats the fault on N consecutive cycles (cycle kinds) or steps (step
// kinds), e.g. alter-stall@cycle=100,count=2:35ms is "late twice". Every planned fault fires,
// each exactly once: two specs for the same kind never replace each other, and a fault that
// ends a session (an abort) is not planned again for the next one.
//
// Cycles count ALTER requests from the start of the campaign (1-based); insertions and
// steps are 1-based as the report numbers them. A step fault fires before that step's
// motion is chosen; drift fires at the start of its insertion, before the free-space bias,
// which then reports it against the last insertion's (so drift needs insertion >= 2 on a
// controller that has not run an insertion yet: the first bias has nothing to compare with).
// Durations are in the cell's time: on the lock-step simulated clock, simulated time.
//
// When each fires is the fault scheduler's (fault_scheduler.hpp); where each acts:
// alter-stall and nnc-stall on the host, on any links (rt/cell/controller/cell_session.cpp);
// the VAL kinds through the simulated VAL's FAULT command (io/val/sim/fault_plan.hpp) and the
// sensor kinds through cellsim's SENSOR command (io/sim/dsp_fault_injector.hpp), both sent
// by the simulated cell's scenario port (rt/cell/campaign/simulated_scenario.cpp), so they
// need the simulated cell. VAL's faults last for
// the session they were planned in. alter-stall acts in real time: on the lock-step
// simulated clock the simulator does not charge the host's turnaround, so use it with
// --clock real.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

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
  kValEStop,
  kOversizeFrame,
};

/// Most repetitions one spec's count=N may ask for.
inline constexpr std::uint64_t kMaxFaultCount = 1000;

std::string_view to_string(FaultKind kind) noexcept;
/// "fx" .. "mz" for InjectSpec::axis 0..5 ("?" otherwise).
std::string_view axis_name(int axis) noexcept;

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
  std::optional<std::uint64_t> count;  // count=N: N consecutive cycles or steps
  std::optional<double> millis;        // ARG with unit ms
  std::optional<double> pounds;        // ARG with unit lb
  std::optional<int> axis;             // ARG as an axis: 0..5 = fx fy fz mx my mz
  std::string text;                    // the spec as given
};

/// Parses and validates one spec. @throw InjectSpecError naming the problem.
InjectSpec parse_inject_spec(std::string_view spec);
/// The single faults a spec stands for: count=N gives N specs on consecutive cycles or steps
/// (each without count, its text marked "(i of N)"); without count, the spec itself.
std::vector<InjectSpec> expand_count(const InjectSpec& spec);

}  // namespace rac::cell
