#pragma once
// Scripted raw input and fault events for the simulated DSP (jr3sim --script FILE), timed in
// 8 kHz samples so tests stay deterministic under any load and on the simulated clock.
//
// One event per line, `#` starts a comment:  <sample> <verb> <arguments...>
//   set F F F F F F         raw level of fx fy fz [lb] mx my mz [lb·in]
//   step AXIS DELTA         raw level of AXIS += DELTA
//   sine AXIS AMP HZ        adds AMP·sin(2π·HZ·t) on AXIS (AMP 0 removes it)
//   noise SIGMA_F SIGMA_M   Gaussian noise on forces [lb] and moments [lb·in] (0 0: off)
//   drift AXIS RATE         drift of RATE [unit/s] on AXIS
//   impact AXIS AMP         an impact spike with a 0.3 s under-damped ring on AXIS
//   saturate AXIS on|off    hold AXIS's ADC at its rail
//   errors HEX              bits OR'ed into the errors word (0 clears), e.g. 0x8000 watchdog
//   freeze | thaw           stop / restart the DSP (count_x and counters stop)
//   dropout N               freeze for N samples, then thaw
//   slow N                  process only every N-th sample (1 = normal)
//   commands on|off         execute / ignore command words
//   end                     jr3sim exits
// AXIS is fx fy fz mx my mz, or all. Events at the same sample apply in file order, before
// that sample's step. Parsing allocates and throws; ScriptRunner::next() is RT safe.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/jr3/dsp_emulator.hpp"
#include "io/jr3/memory_map.hpp"

namespace rac::jr3 {

/// A bad script line: what() names the file, line and the reason.
class ScriptError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ScriptEvent {
  enum class Verb : std::uint8_t {
    kSet,
    kStep,
    kSine,
    kNoise,
    kDrift,
    kImpact,
    kSaturate,
    kErrors,
    kFreeze,
    kThaw,
    kDropout,
    kSlow,
    kCommands,
    kEnd,
  };
  std::uint64_t sample = 0;
  Verb verb = Verb::kSet;
  int axis = -1;  // -1 = all
  std::array<double, 6> args{};
};

/// @throw ScriptError
std::vector<ScriptEvent> parse_script(const std::string& text, const std::string& source_name);
/// @throw ScriptError (also when the file cannot be read)
std::vector<ScriptEvent> load_script(const std::string& path);

class ScriptRunner {
 public:
  /// Events are sorted by sample (stable). Not RT.
  explicit ScriptRunner(std::vector<ScriptEvent> events, Wrench initial = Wrench::Zero());

  /// Applies the events due at sample `n` (n counts calls: 0, 1, 2, ...) to `dsp`, and returns
  /// the raw wrench of that sample. RT safe.
  [[nodiscard]] Wrench next(DspEmulator& dsp) noexcept;
  /// True once an `end` event was reached.
  [[nodiscard]] bool ended() const noexcept { return ended_; }
  [[nodiscard]] std::uint64_t sample() const noexcept { return n_; }

 private:
  void apply(const ScriptEvent& e, DspEmulator& dsp) noexcept;
  std::vector<ScriptEvent> events_;
  std::size_t next_event_ = 0;
  std::uint64_t n_ = 0;
  Wrench level_;
  Wrench sine_amp_ = Wrench::Zero();
  Wrench sine_hz_ = Wrench::Zero();
  std::uint64_t thaw_at_ = 0;
  bool ended_ = false;
};

}  // namespace rac::jr3
