// What is read out of the controller: the report's figures, the status and latency
// figures, the recorder's set-up; and the drain's pass that turns new safety trips and link
// events into the event log's records.
#include "rt/cell/controller/cell_impl.hpp"
#include "rt/cell/controller/fault_records.hpp"
#include "rt/core/realtime_thread.hpp"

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
  const auto& s = nnc->stats();
  std::lock_guard lock(status_mutex);
  status.clock = clock.kind();
  status.profile = profile.name;
  status.kb_pairs = nnc->knowledge_base().size();
  status.learnt_pairs = nnc->knowledge_base().learnt_size();
  status.insertion = s.insertion;
  status.steps = s.steps;
  status.new_patterns = s.new_patterns;
  status.sched_fifo = rt.sched_fifo();
  status.mlockall = rt.mlockall;
  status.rt_fallback = rt::rt_fallback_active();
}

CellStatus CellController::status() const {
  const Impl& m = *impl_;
  CellStatus s;
  {
    std::lock_guard lock(m.status_mutex);
    s = m.status;
  }
  s.learning = learning();
  s.safety = m.safety.describe_active();
  s.alter_cycles = m.alter->cycles_answered();
  s.repeated = m.alter->repeated();
  s.aborts = m.alter->aborted();
  return s;
}

pid_t CellController::simulator_pid() const noexcept { return impl_->links.simulator_pid; }

CellLatency CellController::latency() const {
  const Impl& m = *impl_;
  CellLatency l;
  if (const auto* loop = m.sampler_thread->loop()) {
    l.sampler_wakeup = loop->wakeup_latency().summary();
    l.sampler_work = loop->work_time().summary();
  }
  const auto& monitor = m.alter->monitor();
  l.alter_turnaround = monitor.used().summary();
  l.alter_full_cycle = m.alter->full_cycle().summary();
  l.deadline_met = monitor.met();
  l.near_misses = monitor.near_misses();
  l.late = monitor.missed();
  l.predict = m.predict_time.summary();
  l.retrain = m.retrain_time.summary();
  return l;
}

}  // namespace rac::cell
