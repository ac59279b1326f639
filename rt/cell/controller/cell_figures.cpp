// What is read out of the controller: the report's figures, the status, latency and threads
// lines, the recorder's set-up; and the drain's pass that turns new safety trips and link
// events into the event log's records.
#include <cstdio>

#include "rt/cell/controller/cell_impl.hpp"
#include "rt/cell/controller/fault_records.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/thread_placement.hpp"

namespace rac::cell {

bool CellController::Impl::alter_fault_injected() const {
  return faults.alter_fault_injected(alter->cycles_answered());
}

void CellController::Impl::log_link_event(const LinkEvent& e) {
  if (e.kind == LinkEventKind::kClamped) return;
  if (auto record = link_fault_record(e, alter_fault_injected())) {
    events.record(std::move(*record));
  } else {
    events.log(link_event_text(e));
  }
}

void CellController::Impl::drain_pass() {
  while (auto e = link_events.try_pop()) log_link_event(*e);
  log_safety_trips();
}

void CellController::Impl::log_safety_trips() {
  // A latched cause trips again every sampler cycle until the operator's reset: log each
  // activation once (a new activation has a new first trip time), not every trip. Called by
  // the drain and at the end of every insertion, so no trip is missing from its report.
  const bool alter_injected = alter_fault_injected();
  std::lock_guard lock(trips_mutex);
  const auto snap = safety.snapshot();
  for (std::size_t i = 0; i < snap.size(); ++i) {
    if (!snap[i].active) {
      trips_logged[i].reset();
      continue;
    }
    if (snap[i].first_time == 0 || trips_logged[i] == snap[i].first_time) continue;
    trips_logged[i] = snap[i].first_time;
    FaultScheduler::SensorAttribution by;
    if (snap[i].cause == SafetyCause::kSensorFault) {
      by = faults.attribute_sensor_trip();
    } else if (alter_side(snap[i].cause)) {
      by.injected = alter_injected;
    }
    events.record(safety_trip_record(snap[i], by.injected, by.by));
  }
}

RecordingSetup CellController::Impl::recording_setup() const {
  RecordingSetup s{sampler.config(),
                   sampler_rate(config.sensor, clock),
                   clock.kind() == rt::ClockKind::kSim ? "sim" : "real",
                   {}};
  for (int i = 0; i < 6; ++i) {  // the DSP's raw ADC scale (whole lb / lb·in on the card)
    s.default_full_scale[static_cast<std::size_t>(i)] =
        links.jr3.load(jr3::offset::kDefaultFullScale + static_cast<std::uint32_t>(i));
  }
  return s;
}

CellFigures CellController::figures() const {
  const Impl& m = *impl_;
  CellFigures f;
  f.clock = std::string(rt::to_string(m.clock.kind()));
  f.profile = m.profile.name;
  auto& a = f.alter;
  const auto& status = m.motion_port->status();
  a.cycles = m.alter->cycles_answered();
  a.repeated = m.alter->repeated();
  a.aborts = m.alter->aborted();
  a.near_misses = m.alter->monitor().near_misses();
  a.late = m.alter->monitor().missed();
  a.host_budget_us = rt::to_micros(m.alter->host_budget());
  a.turnaround = m.alter->monitor().used().summary();
  a.rx_frames = status.rx.frames;
  a.rx_garbage = status.rx.garbage_bytes;
  a.rx_bad_check = status.rx.bad_check;
  a.rx_bad_escape = status.rx.bad_escape;
  a.rx_oversize = status.rx.oversize;
  a.rx_truncated = status.rx.truncated;
  a.bad_messages = status.bad_messages;
  if (const auto* loop = m.sampler_thread->loop()) {
    f.sampler_ran = true;
    f.sampler.rate_hz = sampler_rate(m.config.sensor, m.clock);
    f.sampler.samples = loop->cycles();
    f.sampler.overruns = loop->overruns();
    f.sampler.wakeup = loop->wakeup_latency().summary();
  }
  f.predict = m.predict_time.summary();
  f.retrain = m.retrain_time.summary();
  f.sched_fifo = m.rt.sched_fifo();
  f.mlockall = m.rt.mlockall;
  f.faults = m.events.faults();
  return f;
}

void CellController::Impl::refresh_status() {
  char buf[400];
  const auto& s = nnc->stats();
  std::snprintf(buf, sizeof buf,
                "clock=%s profile=%s kb=%zu learnt=%zu insertion=%u step=%u "
                "new_patterns=%u sched_fifo=%s mlockall=%s rt_fallback=%s",
                std::string(rt::to_string(clock.kind())).c_str(), profile.name.c_str(),
                nnc->knowledge_base().size(), nnc->knowledge_base().learnt_size(), s.insertion,
                s.steps, s.new_patterns, rt.sched_fifo() ? "yes" : "no", rt.mlockall ? "yes" : "no",
                rt::rt_fallback_active() ? "yes" : "no");
  std::lock_guard lock(status_mutex);
  status = buf;
}

std::string CellController::status_line() const {
  const Impl& m = *impl_;
  std::lock_guard lock(m.status_mutex);
  return m.status + " learning=" + std::string(nnc::to_string(learning())) +
         " safety=" + m.safety.describe_active() +
         " alter_cycles=" + std::to_string(m.alter->cycles_answered()) +
         " repeated=" + std::to_string(m.alter->repeated()) +
         " aborts=" + std::to_string(m.alter->aborted()) + " " + threads_line();
}

std::string CellController::threads_line() const {
  std::string out = "threads=" + rt::placement_tokens();
  if (impl_->links.simulator_pid > 0)
    out += " simulator_threads=" + rt::placement_tokens(impl_->links.simulator_pid);
  return out;
}

std::string CellController::latency_line() const {
  const Impl& m = *impl_;
  std::string out;
  if (const auto* loop = m.sampler_thread->loop()) {
    out += "sampler_wakeup: " + loop->wakeup_latency().summary().to_text() + "; ";
    out += "sampler_work: " + loop->work_time().summary().to_text() + "; ";
  }
  const auto& monitor = m.alter->monitor();
  out += "alter_turnaround: " + monitor.used().summary().to_text() + "; ";
  out += "alter_full_cycle: " + m.alter->full_cycle().summary().to_text() + "; ";
  out += "alter_deadline: met=" + std::to_string(monitor.met()) +
         " near_misses=" + std::to_string(monitor.near_misses()) +
         " late=" + std::to_string(monitor.missed()) + "; ";
  out += "nnc_predict: " + m.predict_time.summary().to_text() + "; ";
  out += "nnc_retrain: " + m.retrain_time.summary().to_text();
  return out;
}

}  // namespace rac::cell
