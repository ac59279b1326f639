#pragma once
// SensorPort over the sampler: the free-space bias is the sampler's host-side tare; the
// spatial pattern is the steady-state capture after the settle time, plus the peak |F| the
// sampler thread saw while the arm moved and settled.
//
// Thread rule: the NNC worker only.
#include "rt/cell/controller/sampler_thread.hpp"
#include "rt/cell/insertion/cell_ports.hpp"
#include "rt/cell/safety/safety.hpp"
#include "rt/cell/sampler/steady_state_capture.hpp"

namespace rac::cell {

class SamplerSensorPort final : public SensorPort {
 public:
  SamplerSensorPort(Sampler& sampler, SamplerThread& thread, SteadyStateCapture& capture,
                    Safety& safety, rt::Clock& clock);

  std::optional<Wrench> bias() override;
  std::optional<SteadyReading> read_steady() override;
  /// The pattern of the last read_steady(), with its timing (for reports).
  [[nodiscard]] const SpatialPattern& last_pattern() const noexcept { return last_; }

 private:
  Sampler& sampler_;
  SamplerThread& thread_;
  SteadyStateCapture& capture_;
  Safety& safety_;
  rt::Clock& clock_;
  SpatialPattern last_;
};

}  // namespace rac::cell
