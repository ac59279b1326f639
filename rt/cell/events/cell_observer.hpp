#pragma once
// What a live view (the desk, rt/cell/desk) sees of the cell.
#include <string>

#include "rt/cell/insertion/insertion_report.hpp"
#include "rt/cell/insertion/insertion_step.hpp"
#include "rt/cell/sampler/wrench_sample.hpp"

namespace rac::cell {

/// Every call must return within microseconds and never block on a peer: on_sample runs on
/// the drain thread for every telemetry sample (no allocation, no lock), on_event on whichever
/// thread logs an event, on_step and on_insertion on the NNC worker thread (rac-nnc, which
/// runs every insertion; rt/cell/nnc_worker).
class CellObserver {
 public:
  virtual ~CellObserver() = default;
  virtual void on_sample(const WrenchSample& sample) noexcept = 0;
  virtual void on_event(const std::string& line) = 0;
  virtual void on_step(const StepView& step) = 0;
  virtual void on_insertion(const InsertionReport& report) = 0;
};

}  // namespace rac::cell
