#pragma once
// SensorPort over the sampler: the free-space bias is the sampler's host-side tare; the
// spatial pattern is the steady-state capture after the settle time, plus the peak |F| the
// sampler thread saw while the arm moved and settled.
//
// Thread rule: the NNC worker only.
#include <functional>
#include <string>
#include <vector>

#include "rt/cell/controller/sampler_thread.hpp"
#include "rt/cell/insertion/cell_ports.hpp"
#include "rt/cell/safety/safety.hpp"
#include "rt/cell/sampler/steady_state_capture.hpp"

namespace rac::cell {

class SamplerSensorPort final : public SensorPort {
 public:
  /// `grid` (may be empty): when VAL's next requests come, so the settle ends in time for the
  /// next command to catch one (steady_state_capture.hpp).
  SamplerSensorPort(Sampler& sampler, SamplerThread& thread, SteadyStateCapture& capture,
                    Safety& safety, rt::Clock& clock, std::function<RequestGrid()> grid = {});

  std::optional<Wrench> bias() override;
  std::optional<SteadyReading> read_steady() override;
  /// The pattern of the last read_steady(), with its timing (for reports).
  [[nodiscard]] const SpatialPattern& last_pattern() const noexcept { return last_; }
  /// The settle times (each read_steady's wait) since the last call, then forgets them
  /// (reads = 0 when there were none).
  SettleFigures take_settle();

 private:
  Sampler& sampler_;
  SamplerThread& thread_;
  SteadyStateCapture& capture_;
  Safety& safety_;
  rt::Clock& clock_;
  std::function<RequestGrid()> grid_;
  SpatialPattern last_;
  std::vector<rt::Nanos> settles_;  // the worker's own (not RT: it allocates, rarely)
  int ends_[3] = {0, 0, 0};         // by SpatialPattern::End
  int shaved_ = 0;                  // captures shortened to meet a request
};

}  // namespace rac::cell
