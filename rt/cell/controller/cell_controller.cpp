// CellController: construction, lifecycle and the public forwards (cell_impl.hpp lists where
// the rest is).
#include "rt/cell/controller/cell_controller.hpp"

#include <cstdio>

#include "nnc/kb_file.hpp"
#include "rt/cell/controller/cell_impl.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::cell {
namespace {

// What the NNC needs, on the real clock, from the end of a capture to its next command on
// the ALTER channel (predict p99 is well under 1 ms; the rest is wake-up slack).
constexpr rt::Nanos kCommandMargin = 3 * rt::kNanosPerMilli;

// Due at the same simulated instant as the sampler (rank 0), the worker runs after it and
// reads what the sampler published then.
constexpr int kWorkerRank = 1;

}  // namespace

CellController::Impl::Impl(const RacConfig& c, CellProfile p, const nnc::KnowledgeBase& kb,
                           CellLinks l, std::filesystem::path out)
    : config(c),
      profile(std::move(p)),
      links(std::move(l)),
      out_dir(std::move(out)),
      clock(*links.clock),
      events(clock),
      sampler(links.jr3, sampler_config(c.sensor, sampler_rate(c.sensor, clock))),
      capture(sampler, clock,
              capture_config(with_profile(c.sensor, profile), sampler_rate(c.sensor, clock))),
      pending_insertion(with_profile(c.insertion, profile)) {
  std::filesystem::create_directories(out_dir);
  // A save killed half-way (SIGKILL, power) leaves its hidden temporary; the EKB itself is
  // whole (the rename is atomic). Clear those of dead processes so they do not pile up.
  if (const auto stale = nnc::remove_stale_temporaries(out_dir / config.nnc.ekb_file)) {
    events.log("removed " + std::to_string(stale) + " stale knowledge-base temporary file(s)");
  }
  alter = std::make_unique<AlterScheduler>(alter_config(c.alter, c.alter.baud), links.alter, clock,
                                           commands, completions, link_status, &link_events);
  sampler_thread = std::make_unique<SamplerThread>(sampler, clock, safety, alter.get(),
                                                   sampler_rate(c.sensor, clock));
  supervisor = std::make_unique<val::SupervisorTerminal>(std::move(links.supervisor),
                                                         rt::from_seconds(c.supervisor.timeout_s));
  if (links.simulator_pid > 0) {
    // On the simulated clock no real-time wait may decide an outcome: a simulator slow to
    // answer is waited for while its process lives (issue #14); a dead one is named at once.
    supervisor->set_peer(
        {links.simulator_pid,
         "the simulated cell (cellsim, pid " + std::to_string(links.simulator_pid) + ")",
         clock.kind() == rt::ClockKind::kSim,
         [this](const std::string& line) { events.log(line); }});
  }
  // The scenario port's only way to the cell is the supervisor line. A supervisor exchange
  // blocks on the line, not on the clock: the lock-step simulator serves the line while it
  // waits for its participants, so it takes no simulated time (io/sim/cell_process.cpp).
  SupervisorCall call = [this](const std::string& command) { return supervisor->execute(command); };
  scenario = links.scenario ? links.scenario(std::move(call)) : hardware_scenario();
  nnc = std::make_unique<nnc::NncController>(profile.learning, kb.scaling(), kb);
  // The NNC's work between a capture and its command takes real time on the real clock only
  // (on the simulated clock the worker is a lock-step participant: it takes none).
  const rt::Nanos grid_margin = clock.kind() == rt::ClockKind::kSim ? 0 : kCommandMargin;
  sensor_port = std::make_unique<SamplerSensorPort>(
      sampler, *sampler_thread, capture, safety, clock, [this, grid_margin] {
        return RequestGrid{motion_port->status().last_request_at,
                           rt::from_millis(config.alter.period_ms), grid_margin};
      });
  motion_port = std::make_unique<AlterMotionPort>(
      commands, completions, link_status, safety, clock, 10 * rt::from_millis(c.alter.period_ms),
      c.envelope, c.alter.max_linear_mm, c.alter.max_angular_deg);
  // The insertions run on the NNC worker, not on the thread that asks for them (insert()).
  auto* lockstep = dynamic_cast<rt::SimClock*>(&clock);
  nnc_worker = std::make_unique<NncWorker>(
      nnc_worker_setup(c.threads, lockstep != nullptr), lockstep,
      [this](const InsertionPlan& plan, int index) { return insert_now(plan, index); });
  refresh_status();  // status() is whole from the start (start() refreshes the RT set-up)
}

CellController::CellController(const RacConfig& config, CellProfile profile,
                               const nnc::KnowledgeBase& kb, CellLinks links,
                               std::filesystem::path out_dir)
    : impl_(std::make_unique<Impl>(config, std::move(profile), kb, std::move(links),
                                   std::move(out_dir))) {}

CellController::~CellController() { stop(); }

const RtStatus& CellController::start() {
  Impl& m = *impl_;
  const ThreadsConfig& t = m.config.threads;
  if (t.lock_memory) m.rt.mlockall = rt::lock_memory().ok;
  // On the simulated clock nothing is hard real-time: normal scheduling keeps a lock-step
  // campaign from starving the simulator on a two-core machine.
  const bool sim = m.clock.kind() == rt::ClockKind::kSim;
  m.alter_setup = {"rac-alter", t.alter_cpu, sim ? 0 : t.alter_priority, std::size_t{64} * 1024};
  m.rt.alter = m.alter->start(m.alter_setup);
  m.rt.sampler = m.sampler_thread->start(
      {"rac-sampler", t.sampler_cpu, sim ? 0 : t.sampler_priority, std::size_t{64} * 1024});
  m.drain.start([&m] { m.drain_pass(); });
  char buf[200];
  std::snprintf(buf, sizeof buf, "started: sampler %s; alter %s; host budget %.3f ms",
                m.rt.sampler.to_text().c_str(), m.rt.alter.to_text().c_str(),
                rt::to_millis(m.alter->host_budget()));
  m.events.log(buf);
  m.refresh_status();
  return m.rt;
}

void CellController::stop() {
  Impl& m = *impl_;
  // A loop asleep on the simulated clock wakes only when time moves; if the simulator is
  // already gone it never will, so release every waiter (the campaign is over either way).
  if (auto* sim = dynamic_cast<rt::SimClock*>(&m.clock)) sim->shut_down();
  m.sampler_thread->stop();
  m.alter->stop();
  m.drain.stop();
}

InsertionReport CellController::insert(const InsertionPlan& plan, int index) {
  impl_->events.open_insertion(index);
  try {
    InsertionReport report = impl_->nnc_worker->run(plan, index);  // insert_now, on the worker
    impl_->events.close_insertion();
    return report;
  } catch (...) {
    impl_->events.close_insertion();
    throw;
  }
}

std::optional<rt::SimClock::Registration> lockstep_participant(rt::Clock& clock) {
  auto* sim = dynamic_cast<rt::SimClock*>(&clock);
  if (sim == nullptr || sim->registered_here()) return std::nullopt;
  return sim->register_thread(kWorkerRank);
}

std::optional<rt::SimClock::Registration> CellController::join_lockstep() {
  return lockstep_participant(impl_->clock);
}

val::SupervisorReply CellController::supervisor(const std::string& command) {
  return impl_->supervisor->execute(command);
}

nnc::LearningState CellController::learning() const noexcept { return impl_->learning.load(); }
void CellController::set_learning(nnc::LearningState s) noexcept { impl_->learning.store(s); }
ScenarioPort& CellController::scenario() noexcept { return *impl_->scenario; }
WrenchSample CellController::latest_wrench() const { return impl_->drain.latest(); }
std::vector<std::string> CellController::event_log() const { return impl_->events.lines(); }
std::vector<FaultRecord> CellController::fault_records() const { return impl_->events.faults(); }
void CellController::set_event_sink(std::function<void(const std::string&)> sink) {
  impl_->events.set_sink(std::move(sink));
}
void CellController::set_observer(CellObserver* o) noexcept { impl_->events.set_observer(o); }
void CellController::set_heartbeat(std::function<void()> beat) {
  impl_->drain.set_heartbeat(std::move(beat));
}
Safety& CellController::safety() noexcept { return impl_->safety; }
rt::Clock& CellController::clock() noexcept { return impl_->clock; }
nnc::NncController& CellController::nnc() noexcept { return *impl_->nnc; }
const CellProfile& CellController::profile() const noexcept { return impl_->profile; }
const RtStatus& CellController::rt_status() const noexcept { return impl_->rt; }
AlterScheduler& CellController::alter() noexcept { return *impl_->alter; }
Recorder& CellController::recorder() noexcept { return impl_->recorder; }

}  // namespace rac::cell
