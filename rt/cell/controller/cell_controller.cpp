#include "rt/cell/controller/cell_controller.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "nnc/kb_file.hpp"
#include "rt/cell/controller/fault_records.hpp"
#include "rt/cell/controller/supervisor_contact_probe.hpp"
#include "rt/cell/insertion/insertion_procedure.hpp"
#include "rt/cell/nnc_worker/nnc_worker.hpp"
#include "rt/cell/safety/safety_table.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/sim_clock.hpp"
#include "rt/core/thread_placement.hpp"

namespace rac::cell {
namespace {

// The sampler's rate on these links: 8 kHz on the real clock, sim_rate_hz in lock-step.
double sampler_rate(const SensorConfig& s, const rt::Clock& clock) {
  return clock.kind() == rt::ClockKind::kSim ? s.sim_rate_hz : s.rate_hz;
}

// stale_cycles and the tare's 400 samples are given for 8 kHz: keep their durations (5 ms,
// 50 ms) at a lower sampler rate.
SamplerConfig sampler_config(const SensorConfig& s, double rate_hz) {
  SamplerConfig c;
  const double scale = rate_hz / 8000.0;
  c.filter = s.filter;
  c.stale_cycles = std::max(2, static_cast<int>(std::lround(s.stale_cycles * scale)));
  c.tare_samples = std::max(8, static_cast<int>(std::lround(c.tare_samples * scale)));
  c.force_limit_lb = s.force_limit_lb;
  c.moment_limit_lbin = s.moment_limit_lbin;
  c.validate();
  return c;
}

CaptureConfig capture_config(const SensorConfig& s, double rate_hz) {
  CaptureConfig c;
  c.settle = rt::from_seconds(s.settle_s);
  c.window = static_cast<std::size_t>(std::max(2.0, std::round(s.window_s * rate_hz)));
  c.adaptive = s.adaptive_settle;
  c.steady_span =
      std::max(c.window, static_cast<std::size_t>(std::round(s.steady_span_s * rate_hz)));
  c.steady_spread = s.steady_spread_lb;
  c.window_time = static_cast<rt::Nanos>(static_cast<double>(c.window) * 1e9 / rate_hz);
  c.validate();
  return c;
}

AlterSchedulerConfig alter_config(const AlterConfig& a, int baud) {
  AlterSchedulerConfig c;
  c.timing.period = rt::from_millis(a.period_ms);
  c.timing.baud = baud;
  c.near_miss_fraction = a.near_miss_fraction;
  c.max_linear_step = a.max_linear_mm;
  c.max_angle_step = a.max_angular_deg;
  return c;
}

// The simulated VAL's fault for a campaign fault (io/val/sim/fault_plan.hpp), or "".
std::string val_fault(const InjectSpec& spec, std::uint64_t cycles_ahead) {
  const std::string at = "@+" + std::to_string(cycles_ahead);
  switch (spec.kind) {
    case FaultKind::kAlterSqueeze:
      return "squeeze" + at + ":" + std::to_string(*spec.millis);
    case FaultKind::kFrameCorrupt:
      return "badcheck" + at;
    case FaultKind::kGarbage:
      return "garbage" + at + ":64";
    case FaultKind::kDropRequest:
      return "drop" + at;
    case FaultKind::kLineBreak:
      return "break" + at;
    case FaultKind::kValSilent:
      return "silent" + at;
    case FaultKind::kValEStop:
      return "estop" + at;
    case FaultKind::kOversizeFrame:
      return "oversize" + at + ":10240";
    default:
      return "";
  }
}

// The session cycle VAL planned a fault for, from its reply "Fault planned: drop@101"; 0 when
// the reply does not say.
std::uint64_t planned_cycle(const val::SupervisorReply& reply) {
  for (const auto& line : reply.lines) {
    const auto at = line.find('@');
    if (line.find("Fault planned") == std::string::npos || at == std::string::npos) continue;
    return std::strtoull(line.c_str() + at + 1, nullptr, 10);
  }
  return 0;
}

// How long saturate@... holds its channel at the ADC rail: an overload burst. Long enough for
// the sampler to see it at any rate (it trips in the first cycle), short enough that the
// operator's reset after it finds the sensor healthy again.
constexpr double kSaturationBurstMs = 100.0;

// The simulated JR3's fault (cellsim's SENSOR command, io/sim/dsp_fault_injector.hpp) for a
// campaign fault, or "". Drift goes on fz, the axis the insertion loads.
std::string sensor_fault(const InjectSpec& spec) {
  char buf[96];
  switch (spec.kind) {
    case FaultKind::kSensorFreeze:
      std::snprintf(buf, sizeof buf, "SENSOR FREEZE %.3f", *spec.millis);
      return buf;
    case FaultKind::kSaturate:
      std::snprintf(buf, sizeof buf, "SENSOR SATURATE %s %.0f",
                    std::string(axis_name(*spec.axis)).c_str(), kSaturationBurstMs);
      return buf;
    case FaultKind::kDrift:
      std::snprintf(buf, sizeof buf, "SENSOR DRIFT %.4f fz", *spec.pounds);
      return buf;
    default:
      return "";
  }
}

// Faults only the simulated cell can produce (VAL's and the JR3's); the host-side ones
// (alter-stall, nnc-stall) act on any links.
bool needs_simulator(FaultKind kind) {
  return kind != FaultKind::kAlterStall && kind != FaultKind::kNncStall;
}

// What the NNC needs, on the real clock, from the end of a capture to its next command on
// the ALTER channel (predict p99 is well under 1 ms; the rest is wake-up slack).
constexpr rt::Nanos kCommandMargin = 3 * rt::kNanosPerMilli;

// How long reset() lets a fault's condition go away (a thawing DSP, a filter decaying from
// a saturated channel) before it judges each cause.
constexpr rt::Nanos kResetSettle = rt::kNanosPerSecond;
// The live sensor conditions behind a sensor fault or a force limit.
constexpr std::uint32_t kSensorConditions = sample_flag::kStale | sample_flag::kDspError |
                                            sample_flag::kSaturated | sample_flag::kOverForceNow;

}  // namespace

CellController::CellController(const RacConfig& config, CellProfile profile,
                               const nnc::KnowledgeBase& kb, CellLinks links,
                               std::filesystem::path out_dir)
    : config_(config),
      profile_(std::move(profile)),
      links_(std::move(links)),
      out_dir_(std::move(out_dir)),
      clock_(*links_.clock),
      sampler_(links_.jr3, sampler_config(config.sensor, sampler_rate(config.sensor, clock_))),
      capture_(sampler_, clock_,
               capture_config(with_profile(config.sensor, profile_),
                              sampler_rate(config.sensor, clock_))),
      pending_insertion_(with_profile(config.insertion, profile_)) {
  std::filesystem::create_directories(out_dir_);
  // A save killed half-way (SIGKILL, power) leaves its hidden temporary; the EKB itself is
  // whole (the rename is atomic). Clear those of dead processes so they do not pile up.
  if (const auto stale = nnc::remove_stale_temporaries(out_dir_ / config_.nnc.ekb_file)) {
    log_event("removed " + std::to_string(stale) + " stale knowledge-base temporary file(s)");
  }
  alter_ = std::make_unique<AlterScheduler>(alter_config(config.alter, config.alter.baud),
                                            links_.alter, clock_, commands_, completions_,
                                            link_status_, &link_events_);
  sampler_thread_ = std::make_unique<SamplerThread>(sampler_, clock_, safety_, alter_.get(),
                                                    sampler_rate(config.sensor, clock_));
  supervisor_ = std::make_unique<val::SupervisorTerminal>(
      std::move(links_.supervisor), rt::from_seconds(config.supervisor.timeout_s));
  if (links_.simulator_pid > 0) {
    // On the simulated clock no real-time wait may decide an outcome: a simulator slow to
    // answer is waited for while its process lives (issue #14); a dead one is named at once.
    supervisor_->set_peer(
        {links_.simulator_pid,
         "the simulated cell (cellsim, pid " + std::to_string(links_.simulator_pid) + ")",
         clock_.kind() == rt::ClockKind::kSim,
         [this](const std::string& line) { log_event(line); }});
  }
  nnc::FtScaling scaling = kb.scaling();
  nnc_ = std::make_unique<nnc::NncController>(profile_.learning, scaling, kb);
  // The NNC's work between a capture and its command takes real time on the real clock only
  // (on the simulated clock the worker is a lock-step participant: it takes none).
  const rt::Nanos grid_margin = clock_.kind() == rt::ClockKind::kSim ? 0 : kCommandMargin;
  sensor_port_ = std::make_unique<SamplerSensorPort>(
      sampler_, *sampler_thread_, capture_, safety_, clock_, [this, grid_margin] {
        return RequestGrid{motion_port_->status().last_request_at,
                           rt::from_millis(config_.alter.period_ms), grid_margin};
      });
  motion_port_ = std::make_unique<AlterMotionPort>(
      commands_, completions_, link_status_, safety_, clock_,
      10 * rt::from_millis(config.alter.period_ms), config.envelope, config.alter.max_linear_mm,
      config.alter.max_angular_deg);
  auto* lockstep = dynamic_cast<rt::SimClock*>(&clock_);
  nnc_worker_ = std::make_unique<NncWorker>(
      nnc_worker_setup(config.threads, links_.simulated && lockstep != nullptr), lockstep,
      [this](const InsertionPlan& plan, int index) { return insert_now(plan, index); });
}

CellController::~CellController() { stop(); }

bool CellController::bias_now() { return sensor_port_->bias().has_value(); }

std::string CellController::get_param(const std::string& name) const {
  std::lock_guard lock(params_mutex_);
  if (name == "max_steps") return std::to_string(pending_insertion_.max_steps);
  if (name == "end_depth_mm") return std::to_string(pending_insertion_.end_depth_mm);
  return "unknown";
}

std::string CellController::set_param(const std::string& name, double value) {
  std::lock_guard lock(params_mutex_);
  if (name == "max_steps") {
    if (value < 1 || value > 100000 || value != static_cast<int>(value))
      return "max_steps must be a whole number 1..100000";
    pending_insertion_.max_steps = static_cast<int>(value);
    return "";
  }
  if (name == "end_depth_mm") {
    if (value < 0.5 || value > 20) return "end_depth_mm must be 0.5..20";
    pending_insertion_.end_depth_mm = value;
    return "";
  }
  return "unknown parameter " + name;
}

const RtStatus& CellController::start() {
  if (config_.threads.lock_memory) rt_.mlockall = rt::lock_memory().ok;
  const bool sim = links_.simulated && clock_.kind() == rt::ClockKind::kSim;
  // On the simulated clock nothing is hard real-time: normal scheduling keeps a lock-step
  // campaign from starving the simulator on a two-core machine.
  const int sampler_prio = sim ? 0 : config_.threads.sampler_priority;
  const int alter_prio = sim ? 0 : config_.threads.alter_priority;
  alter_setup_ = {"rac-alter", config_.threads.alter_cpu, alter_prio, std::size_t{64} * 1024};
  rt_.alter = alter_->start(alter_setup_);
  rt_.sampler = sampler_thread_->start(
      {"rac-sampler", config_.threads.sampler_cpu, sampler_prio, std::size_t{64} * 1024});
  drain_stop_.store(false);
  drain_ = std::thread([this] { drain_loop(); });
  char buf[200];
  std::snprintf(buf, sizeof buf, "started: sampler %s; alter %s; host budget %.3f ms",
                rt_.sampler.to_text().c_str(), rt_.alter.to_text().c_str(),
                rt::to_millis(alter_->host_budget()));
  log_event(buf);
  refresh_status();
  return rt_;
}

void CellController::stop() {
  // A loop asleep on the simulated clock wakes only when time moves; if the simulator is
  // already gone it never will, so release every waiter (the campaign is over either way).
  if (auto* sim = dynamic_cast<rt::SimClock*>(&clock_)) sim->shut_down();
  if (sampler_thread_) sampler_thread_->stop();
  if (alter_) alter_->stop();
  drain_stop_.store(true);
  if (drain_.joinable()) drain_.join();
}

void CellController::set_event_sink(std::function<void(const std::string&)> sink) {
  std::lock_guard lock(events_mutex_);
  event_sink_ = std::move(sink);
}

void CellController::log_event(const std::string& line) {
  std::function<void(const std::string&)> sink;
  {
    std::lock_guard lock(events_mutex_);
    events_.push_back(line);
    sink = event_sink_;
  }
  spdlog::info("{}", line);
  if (sink) sink(line);
  if (auto* o = observer_.load(std::memory_order_acquire)) o->on_event(line);
}

WrenchSample CellController::latest_wrench() const {
  std::lock_guard lock(wrench_mutex_);
  return latest_drained_;
}

std::vector<std::string> CellController::event_log() const {
  std::lock_guard lock(events_mutex_);
  return events_;
}

std::vector<FaultRecord> CellController::fault_records() const {
  std::lock_guard lock(events_mutex_);
  return fault_records_;
}

void CellController::record_fault(FaultRecord record) {
  {
    std::lock_guard lock(events_mutex_);
    if (!record.insertion) record.insertion = insertion_at(rt::from_seconds(record.time_s));
    fault_records_.push_back(record);
  }
  log_event(record.detail);
}

void CellController::record_fault(FaultRecordKind kind, std::string cause, std::string detail,
                                  bool injected, std::optional<double> value) {
  FaultRecord r;
  r.kind = kind;
  r.time_s = rt::to_seconds(clock_.now());
  r.cause = std::move(cause);
  r.value = value;
  r.injected = injected;
  r.detail = std::move(detail);
  record_fault(std::move(r));
}

std::optional<int> CellController::insertion_at(rt::Nanos time) const {
  for (const auto& s : spans_) {
    if (s.index != 0 && time >= s.start && (!s.end || time <= *s.end)) return s.index;
  }
  return std::nullopt;
}

bool CellController::alter_fault_injected() const {
  const std::uint64_t answered = alter_->cycles_answered();
  const std::uint64_t first = session_first_cycle_.load();
  const std::uint64_t val_fault = val_fault_cycle_.load();
  if (val_fault != 0 && val_fault <= answered + 1) return true;
  std::lock_guard lock(trips_mutex_);
  for (const auto& [start, count] : stall_windows_) {
    if (start <= answered + 1 && start + count > first) return true;
  }
  return false;
}

void CellController::note_val_fault(std::uint64_t cycle) {
  // Only the control thread writes it: the earliest cycle wins.
  const std::uint64_t known = val_fault_cycle_.load();
  if (known == 0 || cycle < known) val_fault_cycle_.store(cycle);
}

void CellController::log_link_event(const LinkEvent& e) {
  if (e.kind == LinkEventKind::kClamped) return;
  if (auto record = link_fault_record(e, alter_fault_injected())) {
    record_fault(std::move(*record));
  } else {
    log_event(link_event_text(e));
  }
}

void CellController::drain_loop() {
  while (!drain_stop_.load(std::memory_order_acquire)) {
    const std::uint64_t drained_before = telemetry_samples_;
    std::optional<WrenchSample> newest;
    while (const auto sample = sampler_.telemetry().try_pop()) {
      ++telemetry_samples_;
      if (auto* o = observer_.load(std::memory_order_acquire)) o->on_sample(*sample);
      recorder_.record(*sample);
      newest = *sample;
    }
    if (newest) {
      std::lock_guard lock(wrench_mutex_);
      latest_drained_ = *newest;
    }
    recorder_.pass_done();
    if (heartbeat_ && telemetry_samples_ != drained_before) heartbeat_();
    while (auto e = link_events_.try_pop()) log_link_event(*e);
    log_safety_trips();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // not RT: plain sleep
  }
}

RecordingSetup CellController::recording_setup() const {
  RecordingSetup s{sampler_.config(),
                   sampler_rate(config_.sensor, clock_),
                   clock_.kind() == rt::ClockKind::kSim ? "sim" : "real",
                   {}};
  for (int i = 0; i < 6; ++i) {  // the DSP's raw ADC scale (whole lb / lb·in on the card)
    s.default_full_scale[static_cast<std::size_t>(i)] =
        links_.jr3.load(jr3::offset::kDefaultFullScale + static_cast<std::uint32_t>(i));
  }
  return s;
}

void CellController::log_safety_trips() {
  // A latched cause trips again every sampler cycle until the operator's reset: log each
  // activation once (a new activation has a new first trip time), not every trip. Called by
  // the drain and at the end of every insertion, so no trip is missing from its report.
  // The ALTER side's attribution takes trips_mutex_ itself: ask before taking it.
  const bool alter_injected = alter_fault_injected();
  std::lock_guard lock(trips_mutex_);
  const auto snap = safety_.snapshot();
  for (std::size_t i = 0; i < snap.size(); ++i) {
    if (!snap[i].active) {
      trips_logged_[i].reset();
      continue;
    }
    if (snap[i].first_time == 0 || trips_logged_[i] == snap[i].first_time) continue;
    trips_logged_[i] = snap[i].first_time;
    bool injected = false;
    std::string by;
    if (snap[i].cause == SafetyCause::kSensorFault) {
      const std::uint64_t fired = sensor_faults_fired_.load();
      injected = fired > sensor_faults_seen_;
      by = last_sensor_fault_;
      sensor_faults_seen_ = fired;
    } else if (alter_side(snap[i].cause)) {
      injected = alter_injected;
    }
    record_fault(safety_trip_record(snap[i], injected, by));
  }
}

val::SupervisorReply CellController::supervisor(const std::string& command) {
  return supervisor_->execute(command);
}

bool CellController::start_alter_session(const InsertionPlan& plan) {
  if (links_.simulated) {
    if (plan.parts != current_parts_) {
      const auto r = supervisor("PARTS " + plan.parts);
      if (!r.ok) throw CampaignError("cellsim refused PARTS " + plan.parts + ": " + r.error);
      current_parts_ = plan.parts;
    }
    char place[96];
    std::snprintf(place, sizeof place, "PLACE %.4f %.4f %.4f", plan.offset[0], plan.offset[1],
                  plan.offset[2]);
    const auto r = supervisor(place);
    if (!r.ok) throw CampaignError(std::string("cellsim refused ") + place + ": " + r.error);
  }
  // A new session: VAL's faults of the last one are gone (forget_session_val_faults).
  val_fault_cycle_.store(0);
  session_first_cycle_.store(alter_->cycles_answered() + 1);
  const auto r = supervisor("EXECUTE ALTER");
  if (!r.ok) {
    record_fault(FaultRecordKind::kAlterSession, "alter_abort", "EXECUTE ALTER failed: " + r.error);
    return false;
  }
  plan_val_faults();
  return motion_port_->wait_for_link(2 * rt::kNanosPerSecond);
}

void CellController::end_alter_session() {
  const auto r = supervisor("NOALTER");
  if (!r.ok) (void)supervisor("ABORT");
  // VAL wrote its NOALTER (or abort) frame before the supervisor's reply: let the ALTER thread
  // read it before the counters are logged, so they come out the same however loaded the
  // machine is (rx_frames differed by one under strace). Real time: the clock stands still.
  for (int i = 0; i < 2000 && motion_port_->status().state == LinkState::kActive; ++i) {
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  forget_session_val_faults();
  log_link_counters();
}

void CellController::forget_session_val_faults() {
  // VAL's fault plan counts cycles within a session: a fault planned "+K" in this session
  // would fire again at the same cycle of every later one (silent@N even silences all of
  // them). Clear it, and plan the campaign-cycle faults this session did not reach again at
  // the next session's start.
  // A fault VAL reached has fired, whatever came of it (a dropped request aborts the session
  // before the host answers that cycle, so the host's count cannot tell): only the faults of
  // cycles VAL never reached are planned again. VAL's STATUS names the last cycle it ran.
  if (session_val_faults_.empty()) return;
  const std::optional<std::uint64_t> reached = val_session_cycle();
  const auto r = supervisor("FAULT CLEAR");
  if (!r.ok) log_event("VAL fault plan not cleared: " + r.error);
  const std::uint64_t answered = alter_->cycles_answered();
  std::lock_guard lock(step_faults_mutex_);
  for (const auto& planned : session_val_faults_) {
    if (!planned.spec.cycle) continue;
    const bool fired = reached && planned.val_cycle != 0 ? planned.val_cycle <= *reached
                                                         : *planned.spec.cycle <= answered;
    if (!fired) step_faults_.push_back(planned.spec);
  }
  session_val_faults_.clear();
}

std::optional<std::uint64_t> CellController::val_session_cycle() {
  const auto r = supervisor("STATUS");
  for (const auto& line : r.lines) {
    const auto at = line.find(" cycle=");
    if (at == std::string::npos) continue;
    return std::strtoull(line.c_str() + at + 7, nullptr, 10);
  }
  return std::nullopt;
}

void CellController::log_envelope_breach(const EnvelopeBreach& breach, InsertionReport& report) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "motion envelope: a move was refused before it was sent: %s excursion %.2f "
                "beyond the limit %.2f (mm or deg from the start pose)",
                to_string(breach.axis), breach.excursion, breach.limit);
  record_fault(FaultRecordKind::kMotionEnvelope, "motion_envelope", buf, false, breach.excursion);
  if (!report.comment.empty()) report.comment += "; ";
  report.comment += buf;
}

void CellController::log_link_counters() {
  // What the link absorbed (repeats, bad frames, line noise): cumulative since start.
  const LinkStatus& s = motion_port_->status();
  char buf[300];
  std::snprintf(
      buf, sizeof buf,
      "link counters: sessions=%llu requests=%llu repeated=%llu aborts=%llu "
      "bad_messages=%llu rx_frames=%llu rx_garbage=%llu rx_bad_check=%llu "
      "rx_truncated=%llu rx_bad_escape=%llu rx_oversize=%llu",
      static_cast<unsigned long long>(s.sessions), static_cast<unsigned long long>(s.requests),
      static_cast<unsigned long long>(s.repeated), static_cast<unsigned long long>(s.aborts),
      static_cast<unsigned long long>(s.bad_messages), static_cast<unsigned long long>(s.rx.frames),
      static_cast<unsigned long long>(s.rx.garbage_bytes),
      static_cast<unsigned long long>(s.rx.bad_check),
      static_cast<unsigned long long>(s.rx.truncated),
      static_cast<unsigned long long>(s.rx.bad_escape),
      static_cast<unsigned long long>(s.rx.oversize));
  log_event(buf);
}

bool CellController::save_ekb(const nnc::KnowledgeBase& kb) {
  try {
    nnc::save_knowledge_base(
        kb, out_dir_ / config_.nnc.ekb_file,
        "EKB saved by rac after an accepted pattern (profile " + profile_.name + ")");
    return true;
  } catch (const std::exception& e) {
    record_fault(FaultRecordKind::kKnowledgeBase, "knowledge_base_error",
                 std::string("knowledge base not saved: ") + e.what());
    return false;
  }
}

void CellController::plan_val_faults() {
  // Cycle-numbered VAL faults go to the simulator once a session runs (its fault plan counts
  // cycles within a session: "+K" from now).
  const std::uint64_t now = alter_->cycles_answered();
  std::vector<InjectSpec> due;
  {
    std::lock_guard lock(step_faults_mutex_);
    for (auto it = step_faults_.begin(); it != step_faults_.end();) {
      if (!it->cycle || *it->cycle <= now) {
        ++it;
        continue;
      }
      due.push_back(*it);
      it = step_faults_.erase(it);
    }
  }
  for (const auto& spec : due) {
    const auto val = val_fault(spec, *spec.cycle - now);
    const auto r = supervisor("FAULT " + val);
    record_injection(
        spec, r.ok,
        "inject " + spec.text + " as VAL fault " + val + (r.ok ? "" : " refused: " + r.error));
    if (r.ok) note_val_fault(*spec.cycle);
    session_val_faults_.push_back({spec, r.ok ? planned_cycle(r) : 0});
  }
}

std::vector<InjectSpec> CellController::take_faults(int insertion, std::optional<int> step) {
  const auto matches = [&](const InjectSpec& f) {
    if (f.insertion != static_cast<std::uint64_t>(insertion)) return false;
    return step ? f.step == static_cast<std::uint64_t>(*step) : !f.step.has_value();
  };
  std::vector<InjectSpec> due;
  std::lock_guard lock(step_faults_mutex_);
  for (auto it = step_faults_.begin(); it != step_faults_.end();) {
    if (matches(*it)) {
      due.push_back(*it);
      it = step_faults_.erase(it);
    } else {
      ++it;
    }
  }
  return due;
}

val::SupervisorReply CellController::supervisor_outside_lockstep(const std::string& command) {
  // A supervisor exchange blocks on the line, not on the clock. The lock-step simulator serves
  // the line while it waits for its participants, so this thread stays one: the exchange
  // takes no simulated time (io/sim/cell_process.cpp).
  return supervisor(command);
}

// Due at the same simulated instant as the sampler (rank 0), the worker runs after it and
// reads what the sampler published then.
constexpr int kWorkerRank = 1;

std::optional<rt::SimClock::Registration> CellController::join_lockstep() {
  auto* sim = dynamic_cast<rt::SimClock*>(&clock_);
  if (sim == nullptr || sim->registered_here()) return std::nullopt;
  return sim->register_thread(kWorkerRank);
}

void CellController::record_injection(const InjectSpec& spec, bool sent, std::string detail) {
  record_fault(sent ? FaultRecordKind::kFaultInjected : FaultRecordKind::kInjectionRefused,
               std::string(to_string(spec.kind)), std::move(detail), sent);
}

void CellController::fire_fault(const InjectSpec& spec) {
  if (spec.kind == FaultKind::kNncStall) {
    record_injection(spec, true, "inject " + spec.text);
    clock_.sleep_until(clock_.now() + rt::from_millis(*spec.millis));
    return;
  }
  const auto val = val_fault(spec, 1);
  const std::string command = !val.empty() ? "FAULT " + val : sensor_fault(spec);
  if (command.empty() || !links_.simulated) {
    record_injection(
        spec, false,
        "inject " + spec.text + ": not available on these links (needs the simulated cell)");
    return;
  }
  if (val.empty() && spec.kind != FaultKind::kDrift) {
    {
      std::lock_guard lock(trips_mutex_);
      last_sensor_fault_ = command;
    }
    sensor_faults_fired_.fetch_add(1);  // before it can trip: the trip's log line says injected
  }
  const auto r = supervisor_outside_lockstep(command);
  if (!val.empty()) session_val_faults_.push_back({spec, r.ok ? planned_cycle(r) : 0});
  if (!val.empty() && r.ok) note_val_fault(alter_->cycles_answered() + 1);  // "@+1"
  record_injection(spec, r.ok,
                   "inject " + spec.text + " as " +
                       (val.empty() ? "sensor fault " + command : "VAL fault " + val) +
                       (r.ok ? "" : " refused: " + r.error));
}

void CellController::before_step(int insertion, int step) {
  refresh_status();
  for (const auto& spec : take_faults(insertion, step)) fire_fault(spec);
}

void CellController::open_insertion_span(int index) {
  std::lock_guard lock(events_mutex_);
  spans_[1] = spans_[0];
  spans_[0] = {index, clock_.now(), std::nullopt};
}

void CellController::close_insertion_span() {
  std::lock_guard lock(events_mutex_);
  spans_[0].end = clock_.now();
}

InsertionReport CellController::insert(const InsertionPlan& plan, int index) {
  open_insertion_span(index);
  try {
    InsertionReport report = nnc_worker_->run(plan, index);  // insert_now on the NNC worker
    close_insertion_span();
    return report;
  } catch (...) {
    close_insertion_span();
    throw;
  }
}

InsertionReport CellController::insert_now(const InsertionPlan& plan, int index) {
  // On the simulated clock this thread is a lock-step participant from the set-up to the end
  // of the session (unless its caller already made it one for a whole campaign).
  const auto participant = join_lockstep();
  InsertionReport failed = report_for(plan, index);
  if (!safety_.motion_allowed()) {
    failed.result = std::string(to_string(result_for(safety_)));
    failed.comment = "safe state before the insertion: " + safety_.describe_active();
    if (auto* o = observer_.load(std::memory_order_acquire)) o->on_insertion(failed);
    return failed;
  }
  if (!start_alter_session(plan)) {
    failed.result = std::string(to_string(InsertionResult::kAlterAbort));
    failed.comment = "the ALTER session did not start";
    if (auto* o = observer_.load(std::memory_order_acquire)) o->on_insertion(failed);
    return failed;
  }
  motion_port_->start_envelope_here();
  InsertionConfig insertion;
  {
    std::lock_guard lock(params_mutex_);
    insertion = pending_insertion_;
  }
  // The traces' contact column: asked of cellsim on the lock-step clock, where it costs no time.
  SupervisorContactProbe truth(
      [this](const std::string& c) { return supervisor_outside_lockstep(c); });
  const bool lockstep_sim = links_.simulated && dynamic_cast<rt::SimClock*>(&clock_) != nullptr;
  InsertionContext ctx{insertion_settings(insertion, config_.sensor, profile_),
                       *nnc_,
                       {*sensor_port_, *motion_port_, lockstep_sim ? &truth : nullptr},
                       safety_,
                       clock_,
                       {[this](int i, int s) { before_step(i, s); },
                        [this](const nnc::KnowledgeBase& kb) { return save_ekb(kb); },
                        [this](const StepView& v) {
                          if (auto* o = observer_.load(std::memory_order_acquire)) o->on_step(v);
                        },
                        &predict_time_, &retrain_time_, &biased_before_}};
  // Insertion-wide faults (drift) act before the procedure's free-space bias, which then
  // sees them against the last insertion's.
  for (const auto& spec : take_faults(index, std::nullopt)) fire_fault(spec);
  InsertionReport report = run_insertion(ctx, plan, index);  // not const: returned by move
  if (const auto breach = motion_port_->take_breach()) log_envelope_breach(*breach, report);
  log_safety_trips();  // the trip that ended it is in the log before the report is filled
  if (const SettleFigures settle = sensor_port_->take_settle(); settle.reads > 0) {
    report.settle = settle;
    log_event("insertion " + std::to_string(index) + " " + describe(settle));
  }
  end_alter_session();
  discard_unsent_motion();
  insertions_run_.store(true, std::memory_order_release);
  refresh_status();
  if (auto* o = observer_.load(std::memory_order_acquire)) o->on_insertion(report);
  return report;
}

WrenchSample CellController::settle_sensor_for_reset() {
  // A condition still there (a frozen DSP, a saturated channel, a filter still decaying from
  // the rail) would latch again at once; and while the sensor fault stays latched its
  // readings trip no force limit. So wait, up to kResetSettle, for the live condition to go,
  // and only then acknowledge the latches.
  const rt::Nanos give_up = clock_.now() + kResetSettle;
  while ((sampler_.latest().read().flags & kSensorConditions) != 0 && clock_.now() < give_up) {
    clock_.sleep_until(clock_.now() + rt::kNanosPerMilli);
  }
  sampler_.request_clear_latches();
  // Give the sampler a few cycles to clear its latches and re-evaluate.
  clock_.sleep_until(clock_.now() + 10 * rt::kNanosPerMilli);
  return sampler_.latest().read();  // this thread is the mailbox's reader
}

void CellController::discard_unsent_motion() {
  // A move the safe state stopped before the ALTER thread took it is still in the command
  // channel, and the scheduler would send it with the first request of the next session:
  // after the operator repositioned the arm, a motion nobody asked for. Only the ALTER
  // thread may pop the channel, so stop it (the join orders its last pop before ours), drop
  // the command here, and start it again.
  if (commands_.size_approx() == 0) return;
  // The ALTER thread may be asleep on the cell's clock (after a line break): on the lock-step
  // clock that sleep ends only when this thread, a participant, sleeps too. So join it from a
  // helper and keep time going meanwhile.
  std::atomic<bool> stopped{false};
  std::thread stopper([&] {
    alter_->stop();
    stopped.store(true, std::memory_order_release);
  });
  while (!stopped.load(std::memory_order_acquire)) {
    clock_.sleep_until(clock_.now() + rt::kNanosPerMilli);
  }
  stopper.join();
  std::size_t dropped = 0;
  while (commands_.try_pop()) ++dropped;
  (void)alter_->start(alter_setup_);
  log_event("dropped " + std::to_string(dropped) +
            " motion command(s) the safe state stopped before they were sent");
}

Safety::ResetResult CellController::reset(bool acknowledge_estop) {
  const auto& link = motion_port_->status();
  // A broken line stays broken until it is reopened: neither the abort it caused nor the lost
  // link is gone.
  const bool line_ok = link.state != LinkState::kLineBroken;
  alter_->clear_fault();
  const WrenchSample latest = settle_sensor_for_reset();
  ClearFacts facts;  // what each cause's safety table row asks of the reset
  facts.force_below_limit = !latest.has(sample_flag::kOverForceNow);
  facts.sensor_healthy = !latest.has(sample_flag::kStale) && !latest.has(sample_flag::kDspError) &&
                         !latest.has(sample_flag::kSaturated);
  facts.line_whole = line_ok;
  facts.link_fault_cleared = !alter_->fault();
  facts.estop_acknowledged = acknowledge_estop;
  return safety_.reset([&](SafetyCause c) { return condition_gone(c, facts); });
}

void CellController::inject(const InjectSpec& spec) {
  if (needs_simulator(spec.kind) && !links_.simulated) {
    throw InjectSpecError(spec.text + ": needs the simulated cell");
  }
  if (spec.kind == FaultKind::kDrift && spec.insertion == 1u &&
      !insertions_run_.load(std::memory_order_acquire)) {
    throw InjectSpecError(spec.text +
                          ": a drift before the first insertion's bias is taken in by it (there "
                          "is no earlier bias to compare with); use insertion=2 or later");
  }
  if (spec.cycle && *spec.cycle <= alter_->cycles_answered()) {
    throw InjectSpecError(spec.text + ": cycle " + std::to_string(*spec.cycle) + " has passed");
  }
  if (spec.kind == FaultKind::kAlterStall) {
    if (clock_.kind() == rt::ClockKind::kSim) {
      // The simulated VAL does not charge the host's turnaround on the simulated clock (a
      // campaign there must not depend on the machine's load): a stall would never be late.
      throw InjectSpecError(spec.text + ": needs the real clock (--clock real)");
    }
    // One window for the whole streak; beside (never instead of) the ones planned before.
    const auto count = static_cast<std::uint32_t>(spec.count.value_or(1));
    if (!alter_->add_stall(rt::from_millis(*spec.millis), *spec.cycle, count)) {
      throw InjectSpecError(spec.text + ": " + std::to_string(HostFaultPlan::kMaxStalls) +
                            " stalls are planned already");
    }
    std::lock_guard lock(trips_mutex_);
    stall_windows_.emplace_back(*spec.cycle, count);
  } else {
    std::lock_guard lock(step_faults_mutex_);
    for (auto& one : expand_count(spec)) step_faults_.push_back(std::move(one));
  }
  log_event("planned " + spec.text);
}

void CellController::load_knowledge_base(const std::filesystem::path& file) {
  const nnc::KnowledgeBase kb = nnc::load_knowledge_base(file, profile_.learning.kb_capacity);
  nnc_ = std::make_unique<nnc::NncController>(profile_.learning, kb.scaling(), kb);
  refresh_status();
  log_event("knowledge base loaded: " + file.string() + " (" + std::to_string(kb.size()) +
            " pairs)");
}

void CellController::save_knowledge_base(const std::filesystem::path& file) const {
  nnc::save_knowledge_base(nnc_->knowledge_base(), file,
                           "saved by rac (profile " + profile_.name + ")");
}

void CellController::teach(nnc::Motion motion) {
  const auto reading = sensor_port_->read_steady();
  if (!reading) throw std::runtime_error("no steady reading to teach (sensor fault or safe state)");
  nnc::KnowledgeBase kb = nnc_->knowledge_base();
  if (kb.learnt_size() > 0)
    throw std::runtime_error(
        "teach adds primitive pairs: drop the learnt ones first (learn start)");
  kb.add_primitive(kb.scaling().scale(reading->wrench).values, motion);
  nnc_ = std::make_unique<nnc::NncController>(profile_.learning, kb.scaling(), kb);
  log_event("taught " + std::string(nnc::to_string(motion)));
}

void CellController::fill_figures(CampaignReport& report) {
  report.clock = std::string(rt::to_string(clock_.kind()));
  report.profile = profile_.name;
  auto& a = report.alter;
  const auto& status = motion_port_->status();
  a.cycles = alter_->cycles_answered();
  a.repeated = alter_->repeated();
  a.aborts = alter_->aborted();
  a.near_misses = alter_->monitor().near_misses();
  a.late = alter_->monitor().missed();
  a.host_budget_us = rt::to_micros(alter_->host_budget());
  a.turnaround = alter_->monitor().used().summary();
  a.rx_frames = status.rx.frames;
  a.rx_garbage = status.rx.garbage_bytes;
  a.rx_bad_check = status.rx.bad_check;
  a.rx_bad_escape = status.rx.bad_escape;
  a.rx_oversize = status.rx.oversize;
  a.rx_truncated = status.rx.truncated;
  a.bad_messages = status.bad_messages;
  if (const auto* loop = sampler_thread_->loop()) {
    report.sampler.rate_hz = sampler_rate(config_.sensor, clock_);
    report.sampler.samples = loop->cycles();
    report.sampler.overruns = loop->overruns();
    report.sampler.wakeup = loop->wakeup_latency().summary();
  }
  report.predict = predict_time_.summary();
  report.retrain = retrain_time_.summary();
  report.rt.sched_fifo = rt_.sched_fifo();
  report.rt.mlockall = rt_.mlockall;
  report.faults = fault_records();
}

std::string CellController::status_line() const {
  std::lock_guard lock(status_mutex_);
  return status_ + " learning=" + std::string(nnc::to_string(learning())) +
         " safety=" + safety_.describe_active() +
         " alter_cycles=" + std::to_string(alter_->cycles_answered()) +
         " repeated=" + std::to_string(alter_->repeated()) +
         " aborts=" + std::to_string(alter_->aborted()) + " " + threads_line();
}

std::string CellController::threads_line() const {
  std::string out = "threads=" + rt::placement_tokens();
  if (links_.simulator_pid > 0)
    out += " simulator_threads=" + rt::placement_tokens(links_.simulator_pid);
  return out;
}

std::string CellController::latency_line() const {
  std::string out;
  if (const auto* loop = sampler_thread_->loop()) {
    out += "sampler_wakeup: " + loop->wakeup_latency().summary().to_text() + "; ";
    out += "sampler_work: " + loop->work_time().summary().to_text() + "; ";
  }
  out += "alter_turnaround: " + alter_->monitor().used().summary().to_text() + "; ";
  out += "alter_full_cycle: " + alter_->full_cycle().summary().to_text() + "; ";
  out += "alter_deadline: met=" + std::to_string(alter_->monitor().met()) +
         " near_misses=" + std::to_string(alter_->monitor().near_misses()) +
         " late=" + std::to_string(alter_->monitor().missed()) + "; ";
  out += "nnc_predict: " + predict_time_.summary().to_text() + "; ";
  out += "nnc_retrain: " + retrain_time_.summary().to_text();
  return out;
}

void CellController::refresh_status() {
  char buf[400];
  const auto& s = nnc_->stats();
  std::snprintf(buf, sizeof buf,
                "clock=%s profile=%s kb=%zu learnt=%zu insertion=%u step=%u "
                "new_patterns=%u sched_fifo=%s mlockall=%s rt_fallback=%s",
                std::string(rt::to_string(clock_.kind())).c_str(), profile_.name.c_str(),
                nnc_->knowledge_base().size(), nnc_->knowledge_base().learnt_size(), s.insertion,
                s.steps, s.new_patterns, rt_.sched_fifo() ? "yes" : "no",
                rt_.mlockall ? "yes" : "no", rt::rt_fallback_active() ? "yes" : "no");
  std::lock_guard lock(status_mutex_);
  status_ = buf;
}

}  // namespace rac::cell
