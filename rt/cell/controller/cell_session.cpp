// One insertion on the controller: the scene, an ALTER session with its planned faults, the
// insertion procedure, the end of the session.
#include <cstdio>
#include <thread>

#include "nnc/kb_file.hpp"
#include "rt/cell/controller/cell_impl.hpp"
#include "rt/cell/insertion/insertion_procedure.hpp"
#include "rt/cell/insertion/insertion_result.hpp"

namespace rac::cell {

InsertionReport CellController::Impl::refused(const InsertionPlan& plan, int index,
                                              std::string result, std::string comment) {
  InsertionReport failed = report_for(plan, index);
  failed.result = std::move(result);
  failed.comment = std::move(comment);
  if (auto* o = observer()) o->on_insertion(failed);
  return failed;
}

InsertionContext CellController::Impl::insertion_context(const InsertionConfig& insertion) {
  // The traces' contact column: asked of the simulated cell on the lock-step clock, where it
  // costs no time.
  ContactProbe* truth = clock.kind() == rt::ClockKind::kSim ? scenario->contact_probe() : nullptr;
  return {insertion_settings(insertion, config.sensor, profile),
          *nnc,
          {*sensor_port, *motion_port, truth},
          safety,
          clock,
          {[this](int i, int s) { before_step(i, s); },
           [this](const nnc::KnowledgeBase& kb) { return save_ekb(kb); },
           [this](const StepView& v) {
             if (auto* o = observer()) o->on_step(v);
           },
           &predict_time, &retrain_time, &biased_before}};
}

InsertionReport CellController::Impl::insert_now(const InsertionPlan& plan, int index) {
  // On the simulated clock this thread is a lock-step participant from the set-up to the end
  // of the session (unless its caller already made it one for a whole campaign).
  const auto participant = lockstep_participant(clock);
  if (!safety.motion_allowed()) {
    return refused(plan, index, std::string(to_string(result_for(safety))),
                   "safe state before the insertion: " + safety.describe_active());
  }
  if (!start_alter_session(plan)) {
    return refused(plan, index, std::string(to_string(InsertionResult::kAlterAbort)),
                   "the ALTER session did not start");
  }
  motion_port->start_envelope_here();
  InsertionConfig insertion;
  {
    std::lock_guard lock(params_mutex);
    insertion = pending_insertion;
  }
  InsertionContext ctx = insertion_context(insertion);
  // Insertion-wide faults (drift) act before the procedure's free-space bias, which then
  // sees them against the last insertion's.
  for (const auto& spec : faults.take(index, std::nullopt)) fire_fault(spec);
  InsertionReport report = run_insertion(ctx, plan, index);  // not const: returned by move
  if (const auto breach = motion_port->take_breach()) log_envelope_breach(*breach, report);
  log_safety_trips();  // the trip that ended it is in the log before the report is filled
  if (const SettleFigures settle = sensor_port->take_settle(); settle.reads > 0) {
    report.settle = settle;
    events.log("insertion " + std::to_string(index) + " " + describe(settle));
  }
  end_alter_session();
  discard_unsent_motion();
  insertions_run.store(true, std::memory_order_release);
  refresh_status();
  if (auto* o = observer()) o->on_insertion(report);
  return report;
}

bool CellController::Impl::start_alter_session(const InsertionPlan& plan) {
  scenario->stage(plan);
  // A new session: VAL's faults of the last one are gone (forget_session_val_faults).
  faults.begin_session(alter->cycles_answered());
  const auto r = supervisor->execute("EXECUTE ALTER");
  if (!r.ok) {
    events.record(FaultRecordKind::kAlterSession, "alter_abort",
                  "EXECUTE ALTER failed: " + r.error);
    return false;
  }
  plan_val_faults();
  return motion_port->wait_for_link(2 * rt::kNanosPerSecond);
}

void CellController::Impl::plan_val_faults() {
  // Cycle-numbered VAL faults go to the simulator once a session runs (its fault plan counts
  // cycles within a session: "+K" from now).
  const std::uint64_t now = alter->cycles_answered();
  for (const auto& spec : faults.take_cycle_faults(now)) {
    const ScenarioReply r = scenario->val_fault(spec, *spec.cycle - now);
    record_injection(
        spec, r.ok, "inject " + spec.text + " as " + r.sent + (r.ok ? "" : " refused: " + r.error));
    faults.val_fault_sent(spec, r.ok, r.val_cycle, *spec.cycle);
  }
}

void CellController::Impl::end_alter_session() {
  const auto r = supervisor->execute("NOALTER");
  if (!r.ok) (void)supervisor->execute("ABORT");
  // VAL wrote its NOALTER (or abort) frame before the supervisor's reply: let the ALTER thread
  // read it before the counters are logged, so they come out the same however loaded the
  // machine is (rx_frames differed by one under strace). Real time: the clock stands still.
  for (int i = 0; i < 2000 && motion_port->status().state == LinkState::kActive; ++i) {
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  forget_session_val_faults();
  log_link_counters();
}

void CellController::Impl::forget_session_val_faults() {
  // VAL's fault plan counts cycles within a session: a fault planned "+K" in this session
  // would fire again at the same cycle of every later one (silent@N even silences all of
  // them). Clear it; the scheduler plans the faults VAL did not reach (its STATUS names the
  // last cycle it ran) again for the next session.
  if (!faults.session_has_val_faults()) return;
  const std::optional<std::uint64_t> reached = scenario->val_session_cycle();
  const auto r = scenario->clear_val_faults();
  if (!r.ok) events.log("VAL fault plan not cleared: " + r.error);
  faults.end_session(reached, alter->cycles_answered());
}

void CellController::Impl::record_injection(const InjectSpec& spec, bool sent, std::string detail) {
  events.record(sent ? FaultRecordKind::kFaultInjected : FaultRecordKind::kInjectionRefused,
                std::string(to_string(spec.kind)), std::move(detail), sent);
}

void CellController::Impl::fire_fault(const InjectSpec& spec) {
  if (spec.kind == FaultKind::kNncStall) {
    record_injection(spec, true, "inject " + spec.text);
    clock.sleep_until(clock.now() + rt::from_millis(*spec.millis));
    return;
  }
  const bool val_side = side_of(spec.kind) == FaultSide::kVal;
  ScenarioReply r;
  if (val_side) {
    r = scenario->val_fault(spec, 1);
  } else {
    // An injected freeze or saturation is noted before it can trip: the trip's record says
    // injected. A drift trips nothing by itself.
    const bool trips = spec.kind != FaultKind::kDrift;
    r = scenario->sensor_fault(spec, [&](const std::string& command) {
      if (trips) faults.sensor_fault_sent(command);
    });
  }
  if (r.sent.empty()) {
    record_injection(spec, false,
                     "inject " + spec.text + ": not available on these links (" + r.error + ")");
    return;
  }
  if (val_side) faults.val_fault_sent(spec, r.ok, r.val_cycle, alter->cycles_answered() + 1);
  record_injection(spec, r.ok,
                   "inject " + spec.text + " as " + r.sent + (r.ok ? "" : " refused: " + r.error));
}

void CellController::Impl::before_step(int insertion, int step) {
  refresh_status();
  for (const auto& spec : faults.take(insertion, step)) fire_fault(spec);
}

void CellController::Impl::discard_unsent_motion() {
  // A move the safe state stopped before the ALTER thread took it is still in the command
  // channel, and the scheduler would send it with the first request of the next session:
  // after the operator repositioned the arm, a motion nobody asked for. Only the ALTER
  // thread may pop the channel, so stop it (the join orders its last pop before ours), drop
  // the command here, and start it again.
  if (commands.size_approx() == 0) return;
  // The ALTER thread may be asleep on the cell's clock (after a line break): on the lock-step
  // clock that sleep ends only when this thread, a participant, sleeps too. So join it from a
  // helper and keep time going meanwhile.
  std::atomic<bool> stopped{false};
  std::thread stopper([&] {
    alter->stop();
    stopped.store(true, std::memory_order_release);
  });
  while (!stopped.load(std::memory_order_acquire)) {
    clock.sleep_until(clock.now() + rt::kNanosPerMilli);
  }
  stopper.join();
  std::size_t dropped = 0;
  while (commands.try_pop()) ++dropped;
  (void)alter->start(alter_setup);
  events.log("dropped " + std::to_string(dropped) +
             " motion command(s) the safe state stopped before they were sent");
}

bool CellController::Impl::save_ekb(const nnc::KnowledgeBase& kb) {
  try {
    nnc::save_knowledge_base(
        kb, out_dir / config.nnc.ekb_file,
        "EKB saved by rac after an accepted pattern (profile " + profile.name + ")");
    return true;
  } catch (const std::exception& e) {
    events.record(FaultRecordKind::kKnowledgeBase, "knowledge_base_error",
                  std::string("knowledge base not saved: ") + e.what());
    return false;
  }
}

void CellController::Impl::log_envelope_breach(const EnvelopeBreach& breach,
                                               InsertionReport& report) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "motion envelope: a move was refused before it was sent: %s excursion %.2f "
                "beyond the limit %.2f (mm or deg from the start pose)",
                to_string(breach.axis), breach.excursion, breach.limit);
  events.record(FaultRecordKind::kMotionEnvelope, "motion_envelope", buf, false, breach.excursion);
  if (!report.comment.empty()) report.comment += "; ";
  report.comment += buf;
}

void CellController::Impl::log_link_counters() {
  // What the link absorbed (repeats, bad frames, line noise): cumulative since start.
  const LinkStatus& s = motion_port->status();
  const auto n = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "link counters: sessions=%llu requests=%llu repeated=%llu aborts=%llu "
                "bad_messages=%llu rx_frames=%llu rx_garbage=%llu rx_bad_check=%llu "
                "rx_truncated=%llu rx_bad_escape=%llu rx_oversize=%llu",
                n(s.sessions), n(s.requests), n(s.repeated), n(s.aborts), n(s.bad_messages),
                n(s.rx.frames), n(s.rx.garbage_bytes), n(s.rx.bad_check), n(s.rx.truncated),
                n(s.rx.bad_escape), n(s.rx.oversize));
  events.log(buf);
}

}  // namespace rac::cell
