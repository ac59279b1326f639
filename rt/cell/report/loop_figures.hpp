#pragma once
// The loop, link and RT figures a report carries (report.json "alter", "sampler", "rt"), and
// the cell's own share of a report (CellFigures: what the controller measured and recorded).
// Here, below both, so that the controller fills them without knowing the campaign's report
// (rt/cell/campaign/campaign_report.hpp includes this header).
#include <cstdint>
#include <string>
#include <vector>

#include "rt/cell/report/fault_record.hpp"
#include "rt/core/latency_histogram.hpp"

namespace rac::cell {

struct AlterFigures {
  std::uint64_t cycles = 0, late = 0, repeated = 0, aborts = 0, near_misses = 0;
  double host_budget_us = 0;
  rt::LatencySummary turnaround;
  // What the link absorbed, since start (report.json "alter.link"): the host's decoder of
  // VAL's bytes, and frames whose data did not parse.
  std::uint64_t rx_frames = 0, rx_garbage = 0, rx_bad_check = 0, rx_bad_escape = 0, rx_oversize = 0,
                rx_truncated = 0, bad_messages = 0;
};

struct SamplerFigures {
  double rate_hz = 0;
  std::uint64_t samples = 0, overruns = 0;
  rt::LatencySummary wakeup;
};

struct RtFigures {
  bool sched_fifo = false, mlockall = false, preempt_rt = false;
  std::string isolated_cpus;
};

/// What the controller gives a report (CellController::figures()): the machine's share of
/// RtFigures (preempt_rt, isolated_cpus) is the campaign's to fill.
struct CellFigures {
  std::string clock;  // real | sim
  std::string profile;
  AlterFigures alter;
  SamplerFigures sampler;  // left at zero when the sampler loop never ran
  bool sampler_ran = false;
  rt::LatencySummary predict, retrain;
  bool sched_fifo = false, mlockall = false;
  std::vector<FaultRecord> faults;  // safety trips, link faults, injections, in order
};

}  // namespace rac::cell
