#include "rt/cell/console/console_status_text.hpp"

#include <cstdio>

#include "rt/core/thread_placement.hpp"

namespace rac::cell {

std::string status_line(const CellController& cell) {
  const CellStatus s = cell.status();
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "clock=%s profile=%s kb=%zu learnt=%zu insertion=%u step=%u "
                "new_patterns=%u sched_fifo=%s mlockall=%s rt_fallback=%s",
                std::string(rt::to_string(s.clock)).c_str(), s.profile.c_str(), s.kb_pairs,
                s.learnt_pairs, s.insertion, s.steps, s.new_patterns, s.sched_fifo ? "yes" : "no",
                s.mlockall ? "yes" : "no", s.rt_fallback ? "yes" : "no");
  return std::string(buf) + " learning=" + std::string(nnc::to_string(s.learning)) +
         " safety=" + s.safety + " alter_cycles=" + std::to_string(s.alter_cycles) +
         " repeated=" + std::to_string(s.repeated) + " aborts=" + std::to_string(s.aborts) + " " +
         threads_line(cell);
}

std::string threads_line(const CellController& cell) {
  std::string out = "threads=" + rt::placement_tokens();
  if (cell.simulator_pid() > 0)
    out += " simulator_threads=" + rt::placement_tokens(cell.simulator_pid());
  return out;
}

std::string latency_line(const CellController& cell) {
  const CellLatency l = cell.latency();
  std::string out;
  if (l.sampler_wakeup) out += "sampler_wakeup: " + l.sampler_wakeup->to_text() + "; ";
  if (l.sampler_work) out += "sampler_work: " + l.sampler_work->to_text() + "; ";
  out += "alter_turnaround: " + l.alter_turnaround.to_text() + "; ";
  out += "alter_full_cycle: " + l.alter_full_cycle.to_text() + "; ";
  out += "alter_deadline: met=" + std::to_string(l.deadline_met) +
         " near_misses=" + std::to_string(l.near_misses) + " late=" + std::to_string(l.late) + "; ";
  out += "nnc_predict: " + l.predict.to_text() + "; ";
  out += "nnc_retrain: " + l.retrain.to_text();
  return out;
}

}  // namespace rac::cell
