#include "rt/cell/alter/alter_scheduler.hpp"

#include <algorithm>
#include <variant>

namespace rac::cell {

using val::IoStatus;

AlterScheduler::AlterScheduler(const AlterSchedulerConfig& config, val::SerialLine& line,
                               rt::Clock& clock, rt::SpscChannel<MotionCommand>& commands,
                               rt::SpscChannel<MotionCompletion>& completions,
                               rt::Mailbox<LinkStatus>& status, rt::SpscChannel<LinkEvent>* events)
    : config_(config),
      line_(&line),
      clock_(clock),
      commands_(commands),
      completions_(completions),
      status_box_(status),
      events_(events),
      monitor_(rt::DeadlineConfig{config.near_miss_fraction, 2, 2}) {
  if (config_.silence_timeout <= 0) config_.silence_timeout = config_.timing.period * 5 / 2;
  status_.host_budget = config_.timing.nominal_host_budget();
  publish();
}

AlterScheduler::~AlterScheduler() { stop(); }

bool AlterScheduler::safe_state() const noexcept {
  return external_safe_.load(std::memory_order_acquire) || fault();
}

bool AlterScheduler::fault() const noexcept {
  // The deadline monitor's fault counts once send_reply() has published its kind (below).
  return fault_.load(std::memory_order_acquire);
}

void AlterScheduler::clear_fault() noexcept {
  fault_.store(false, std::memory_order_release);
  fault_abort_.store(0, std::memory_order_release);
  near_miss_fault_.store(false, std::memory_order_release);
  monitor_.clear_fault();
}

void AlterScheduler::stall_replies(rt::Nanos stall, std::uint64_t first,
                                   std::uint32_t count) noexcept {
  planned_ = HostFaultPlan{};
  planned_.stalls[0] = StallWindow{stall, first, count};
  faults_.publish(planned_);
}

bool AlterScheduler::add_stall(rt::Nanos stall, std::uint64_t first, std::uint32_t count) noexcept {
  const std::uint64_t answered = answered_.load(std::memory_order_acquire);
  for (auto& w : planned_.stalls) {
    if (w.count == 0 || w.first + w.count <= answered + 1) {  // free, or passed
      w = StallWindow{stall, first, count};
      faults_.publish(planned_);
      return true;
    }
  }
  return false;
}

void AlterScheduler::rebind_line(val::SerialLine& line) noexcept {
  line_ = &line;
  decoder_.reset();
  status_.state = LinkState::kWaitingForStart;
  publish();
}

rt::SetupReport AlterScheduler::start(const rt::ThreadSetup& setup) {
  stop_.store(false, std::memory_order_release);
  thread_.start(setup, [this] { run(stop_); });
  return thread_.report();
}

void AlterScheduler::stop() {
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

void AlterScheduler::run(const std::atomic<bool>& stop) noexcept {
  while (!stop.load(std::memory_order_acquire)) {
    if (step(config_.idle_wait) == StepResult::kLineBroken) {
      // Nothing more can arrive; wait for the owner to stop us and reopen the line.
      (void)clock_.sleep_until(clock_.now() + config_.idle_wait);
    }
  }
}

// ---- the cycle ----

StepResult AlterScheduler::step(rt::Nanos max_wait) noexcept {
  if (status_.state == LinkState::kLineBroken) return StepResult::kLineBroken;
  if (const std::uint8_t reason = pending_exception_.exchange(0, std::memory_order_acq_rel);
      reason != 0) {
    std::array<std::uint8_t, val::kMaxFramedMessage> frame{};
    const val::EncodeResult e = val::encode_framed(
        val::HostException{static_cast<val::HostExceptionReason>(reason)}, frame);
    if (e.ok()) (void)line_->write_all({frame.data(), e.size}, config_.timing.period);
  }
  rt::Nanos now = clock_.now();
  const bool watching = status_.state == LinkState::kActive && !silence_reported_;
  // Silence is judged on the time this thread was there to hear a request: a wait that woke
  // later than it asked (this CPU stalled, VAL's simulator with it) does not count.
  const rt::Nanos silence_at = status_.last_request_at + config_.silence_timeout + own_stall_;
  const rt::Nanos wait = watching ? std::clamp<rt::Nanos>(silence_at - now, 0, max_wait) : max_wait;
  const val::IoResult r = line_->read_some(rx_buf_, wait);
  const rt::Nanos t_read = clock_.now();
  if (r.status == IoStatus::kTimeout && clock_.kind() == rt::ClockKind::kReal &&
      t_read - (now + wait) > kOwnStall) {
    own_stall_ += t_read - (now + wait);
    own_stalls_.fetch_add(1, std::memory_order_relaxed);
    if (watching && t_read < status_.last_request_at + config_.silence_timeout + own_stall_) {
      return StepResult::kIdle;
    }
  }
  if (r.status == IoStatus::kClosed || r.status == IoStatus::kError) {
    finish_unconfirmed(t_read);
    enter_fault(LinkState::kLineBroken, LinkEventKind::kLineBroken,
                static_cast<std::uint32_t>(r.error), t_read);
    return StepResult::kLineBroken;
  }
  if (r.status == IoStatus::kTimeout) {
    if (watching && t_read >= silence_at) {
      silence_reported_ = true;
      enter_fault(LinkState::kSilent, LinkEventKind::kSilence, 0, t_read);
      return StepResult::kSilence;
    }
    return StepResult::kIdle;
  }
  for (std::size_t i = 0; i < r.bytes; ++i) {
    if (decoder_.feed(rx_buf_[i]) == val::FrameDecoder::Event::kFrame)
      handle_frame(decoder_.frame(), t_read);
  }
  status_.rx = decoder_.stats();
  publish();
  return StepResult::kHandled;
}

void AlterScheduler::handle_frame(std::span<const std::uint8_t> data, rt::Nanos t_read) noexcept {
  const val::ParseResult p = val::parse_message(data);
  if (!p.ok()) {
    ++status_.bad_messages;
    emit(LinkEventKind::kBadMessage, t_read, 0, static_cast<std::uint32_t>(p.error));
    return;
  }
  if (const auto* start = std::get_if<val::AlterStart>(&p.message)) {
    handle_start(*start, t_read);
  } else if (const auto* req = std::get_if<val::PathRequest>(&p.message)) {
    if (status_.state != LinkState::kActive && status_.state != LinkState::kSilent) {
      ++status_.bad_messages;  // a request outside a session: never answered
      emit(LinkEventKind::kBadMessage, t_read, 0, 0);
      return;
    }
    handle_request(*req, val::framed_size(data), t_read);
  } else if (const auto* abort = std::get_if<val::Abort>(&p.message)) {
    status_.last_abort = static_cast<std::uint8_t>(abort->code);
    fault_abort_.store(static_cast<std::uint8_t>(abort->code), std::memory_order_release);
    aborts_.fetch_add(1, std::memory_order_relaxed);
    ++status_.aborts;
    handle_end(abort->last_applied, status_.pose, t_read);
    enter_fault(LinkState::kAborted, LinkEventKind::kAbort, static_cast<std::uint32_t>(abort->code),
                t_read);
  } else if (const auto* end = std::get_if<val::NoAlter>(&p.message)) {
    handle_end(end->last_applied, status_.pose, t_read);
    status_.state = LinkState::kEnded;
    emit(LinkEventKind::kNoAlter, t_read, status_.last_request_seq, 0);
  } else {
    ++status_.bad_messages;  // host-to-robot message types never come from VAL
    emit(LinkEventKind::kBadMessage, t_read, 0, 0);
  }
}

void AlterScheduler::handle_start(const val::AlterStart& m, rt::Nanos t) noexcept {
  finish_unconfirmed(t);  // a session that ended without a verdict (silence)
  status_.state = LinkState::kActive;
  status_.mode = m.mode;
  ++status_.sessions;
  status_.last_request_at = t;  // the first request is due within ~one period
  silence_reported_ = false;
  have_reply_ = false;
  total_offset_ = {};
  publish();  // before the ack: whoever sees VAL's "ALTER started" sees this session
  std::array<std::uint8_t, val::kMaxFramedMessage> frame{};
  const val::EncodeResult e = val::encode_framed(val::Ack{m.mode}, frame);
  if (e.ok()) (void)line_->write_all({frame.data(), e.size}, config_.timing.period);
  emit(LinkEventKind::kAlterStarted, t, 0,
       static_cast<std::uint32_t>(m.mode.frame) |
           (static_cast<std::uint32_t>(m.mode.accumulation) << 1));
}

void AlterScheduler::handle_end(std::uint8_t last_applied, const val::Pose& pose,
                                rt::Nanos t) noexcept {
  resolve_in_flight(last_applied, pose, t);
  if (in_flight_) {
    held_ = in_flight_->command;  // not applied: send it first after the restart
    in_flight_.reset();
  }
  have_reply_ = false;
}

void AlterScheduler::handle_request(const val::PathRequest& m, std::size_t request_bytes,
                                    rt::Nanos t_read) noexcept {
  status_.pose = m.pose;
  status_.last_request_at = t_read;
  own_stall_ = 0;
  if (status_.state == LinkState::kSilent) status_.state = LinkState::kActive;  // fault stays
  silence_reported_ = false;
  if (m.repeated) {
    repeated_.fetch_add(1, std::memory_order_relaxed);
    ++status_.repeated;
    emit(LinkEventKind::kRepeated, t_read, request_counter_, m.seq, last_turnaround_);
  }
  if (!(have_reply_ && m.seq == reply_seq_)) {
    ++request_counter_;
    resolve_in_flight(m.last_applied, m.pose, t_read);
    prepare_reply(m);
  }
  status_.last_request_seq = request_counter_;
  send_reply(request_bytes, t_read);
}

void AlterScheduler::resolve_in_flight(std::uint8_t last_applied, const val::Pose& pose,
                                       rt::Nanos t) noexcept {
  if (!in_flight_) return;
  if (in_flight_->wire_seq != last_applied) {
    // VAL did not apply it (the reply was late or lost). Within a session VAL repeats the
    // request in that case, so this only happens at the end of one: keep it for a resend.
    held_ = in_flight_->command;
    in_flight_.reset();
    return;
  }
  if (status_.mode.accumulation == val::Accumulation::kNonCumulative) {
    const auto a = total_offset_.values(), b = in_flight_->sent.values();
    std::array<double, 6> sum{};
    for (std::size_t i = 0; i < 6; ++i) sum[i] = a[i] + b[i];
    total_offset_ = val::Increment::from(sum);
  }
  const MotionCompletion c{in_flight_->command.seq,
                           in_flight_->request_seq,
                           CompletionOutcome::kApplied,
                           in_flight_->clamped,
                           in_flight_->sent,
                           pose,
                           t};
  (void)completions_.try_push(c);  // a full channel counts a drop (the NNC fell behind)
  in_flight_.reset();
}

void AlterScheduler::finish_unconfirmed(rt::Nanos t) noexcept {
  if (!in_flight_) return;
  const MotionCompletion c{in_flight_->command.seq,
                           in_flight_->request_seq,
                           CompletionOutcome::kUnconfirmed,
                           in_flight_->clamped,
                           in_flight_->sent,
                           status_.pose,
                           t};
  (void)completions_.try_push(c);
  in_flight_.reset();
}

val::Increment AlterScheduler::clamp(const val::Increment& in, bool& clamped) const noexcept {
  auto v = in.values();
  clamped = false;
  for (std::size_t i = 0; i < 6; ++i) {
    const double limit = i < 3 ? config_.max_linear_step : config_.max_angle_step;
    const double c = std::clamp(v[i], -limit, limit);
    if (c != v[i]) clamped = true;
    v[i] = c;
  }
  return val::Increment::from(v);
}

void AlterScheduler::prepare_reply(const val::PathRequest& m) noexcept {
  val::PathReply reply;
  reply.seq = m.seq;
  const bool nc = status_.mode.accumulation == val::Accumulation::kNonCumulative;
  val::Increment values = nc ? total_offset_ : val::Increment{};
  if (safe_state()) {
    reply.flags = val::kFlagSafeState;
  } else {
    std::optional<MotionCommand> cmd = held_;
    held_.reset();
    if (!cmd) cmd = commands_.try_pop();
    if (cmd) {
      InFlight f{*cmd, {}, false, m.seq, request_counter_};
      f.sent = clamp(cmd->increment, f.clamped);
      reply.flags =
          static_cast<std::uint8_t>(val::kFlagCommand | (f.clamped ? val::kFlagClamped : 0));
      if (f.clamped) {
        ++status_.clamped;
        emit(LinkEventKind::kClamped, clock_.now(), request_counter_, 0);
      }
      const auto base = values.values(), add = f.sent.values();
      std::array<double, 6> sum{};
      for (std::size_t i = 0; i < 6; ++i) sum[i] = base[i] + add[i];
      values = val::Increment::from(sum);
      in_flight_ = f;
    } else if (external_hold_.load(std::memory_order_acquire)) {
      reply.flags = val::kFlagSafeState;  // the step is done: hold
    }
  }
  reply.values = values;
  const val::EncodeResult e = val::encode_framed(reply, reply_frame_);
  if (!e.ok()) {  // only a non-cumulative offset beyond ±327 mm: hold the motion instead
    reply.values = nc ? total_offset_ : val::Increment{};
    reply.flags = val::kFlagSafeState;
    if (in_flight_) held_ = in_flight_->command;
    in_flight_.reset();
    reply_size_ = val::encode_framed(reply, reply_frame_).size;
  } else {
    reply_size_ = e.size;
  }
  reply_seq_ = m.seq;
  have_reply_ = true;
}

void AlterScheduler::send_reply(std::size_t request_bytes, rt::Nanos t_read) noexcept {
  const std::uint64_t cycle = answered_.load(std::memory_order_relaxed) + 1;
  const HostFaultPlan& plan = faults_.read();
  rt::Nanos stall = 0;
  for (const auto& w : plan.stalls) {
    if (w.count > 0 && cycle >= w.first && cycle < w.first + w.count)
      stall = std::max(stall, w.stall);
  }
  if (stall > 0) (void)clock_.sleep_until(t_read + stall);
  std::array<std::uint8_t, val::kMaxFramedMessage> out = reply_frame_;
  if (plan.corrupt_count > 0 && cycle >= plan.corrupt_first &&
      cycle < plan.corrupt_first + plan.corrupt_count) {
    out[reply_size_ - 1] ^= 0x5A;
  }
  // The reply is done when it is handed to the line. Read the clock before the write: once
  // the last byte is out, a lock-step simulator may advance simulated time before this thread
  // runs again, and that time is not the host's.
  const rt::Nanos done = clock_.now();
  const val::IoResult w = line_->write_all({out.data(), reply_size_}, config_.timing.period);
  answered_.store(cycle, std::memory_order_release);
  last_turnaround_ = done - t_read;
  ++status_.requests;
  if (w.status == IoStatus::kClosed || w.status == IoStatus::kError)
    return;  // next read reports it
  const rt::Nanos wire =
      config_.timing.wire_time(request_bytes) + config_.timing.wire_time(reply_size_);
  const rt::Nanos budget = config_.timing.period - wire;
  const bool had_fault = monitor_.fault();
  const rt::DeadlineOutcome o = monitor_.record(request_counter_, t_read, t_read + budget, done);
  full_cycle_.record(done - t_read + wire);
  if (o == rt::DeadlineOutcome::kNearMiss)
    emit(LinkEventKind::kNearMiss, done, request_counter_, 0, done - t_read);
  if (o == rt::DeadlineOutcome::kMissed)
    emit(LinkEventKind::kLate, done, request_counter_, 0, done - t_read);
  if (!had_fault && monitor_.fault()) {
    // A streak that ends on a near-miss is the near-miss streak (VAL has not given up yet);
    // one that ends on a late reply is VAL's own abort's business. The kind is stored before
    // the fault flag: the sampler thread reads the flag, then the kind, and names the cause
    // from it (a flag seen first read as an abort with code 0, alter_abort).
    if (o == rt::DeadlineOutcome::kNearMiss)
      near_miss_fault_.store(true, std::memory_order_release);
    fault_.store(true, std::memory_order_release);
    emit(LinkEventKind::kDeadlineFault, done, request_counter_, 0);
  }
}

void AlterScheduler::enter_fault(LinkState state, LinkEventKind kind, std::uint32_t code,
                                 rt::Nanos t) noexcept {
  status_.state = state;
  fault_.store(true, std::memory_order_release);
  emit(kind, t, status_.last_request_seq, code);
  publish();
}

void AlterScheduler::emit(LinkEventKind kind, rt::Nanos t, std::uint64_t seq, std::uint32_t code,
                          rt::Nanos value) noexcept {
  if (events_ != nullptr) (void)events_->try_push(LinkEvent{kind, t, seq, code, value});
}

void AlterScheduler::publish() noexcept {
  status_.fault = fault();
  status_.safe_state = safe_state();
  status_box_.publish(status_);
}

}  // namespace rac::cell
