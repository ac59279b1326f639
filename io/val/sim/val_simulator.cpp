#include "io/val/sim/val_simulator.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace rac::val {
namespace {

constexpr rt::Nanos kWriteTimeout = 100 * rt::kNanosPerMilli;

timespec to_timespec(rt::Nanos ns) noexcept {
  if (ns < 0) ns = 0;
  return {static_cast<time_t>(ns / rt::kNanosPerSecond),
          static_cast<long>(ns % rt::kNanosPerSecond)};
}

double wrap_angle(double a) noexcept {
  a = std::fmod(a, 360.0);
  if (a > 180.0) a -= 360.0;
  if (a <= -180.0) a += 360.0;
  return a;
}

}  // namespace

ValSimulator::ValSimulator(ValSimConfig config, SerialLine alter, SerialLine supervisor,
                           rt::Clock& clock, TimingMode mode)
    : config_(config),
      alter_(std::move(alter)),
      supervisor_(std::move(supervisor)),
      clock_(clock),
      mode_(mode),
      default_arm_(config.home),
      arm_(&default_arm_) {}

ValSimulator::~ValSimulator() = default;

void ValSimulator::set_arm(ArmModel* arm) noexcept { arm_ = arm != nullptr ? arm : &default_arm_; }

void ValSimulator::set_control(int in_fd, int out_fd) noexcept {
  control_in_ = in_fd;
  control_out_ = out_fd;
}

Pose ValSimulator::pose() const { return arm_->pose(); }

// ---- input multiplexing ----

bool ValSimulator::poll_until(rt::Nanos real_deadline, bool want_alter) {
  std::array<pollfd, 3> fds{};
  int n = 0;
  int alter_ix = -1, sup_ix = -1, ctl_ix = -1;
  if (alter_.is_open()) {
    alter_ix = n;
    fds[static_cast<std::size_t>(n++)] = {alter_.native_handle(), POLLIN, 0};
  }
  if (supervisor_.is_open()) {
    sup_ix = n;
    fds[static_cast<std::size_t>(n++)] = {supervisor_.native_handle(), POLLIN, 0};
  }
  if (control_in_ >= 0) {
    ctl_ix = n;
    fds[static_cast<std::size_t>(n++)] = {control_in_, POLLIN, 0};
  }
  const timespec ts = to_timespec(real_deadline - rt::real_clock().now());
  const int r = ::ppoll(fds.data(), static_cast<nfds_t>(n), &ts, nullptr);
  if (r <= 0) return false;
  auto ready = [&](int ix) {
    return ix >= 0 &&
           (fds[static_cast<std::size_t>(ix)].revents & (POLLIN | POLLHUP | POLLERR)) != 0;
  };
  if (ready(sup_ix)) service_line(supervisor_, supervisor_pending_, -1);
  if (ready(ctl_ix)) {
    std::array<char, 512> buf{};
    const ssize_t got = ::read(control_in_, buf.data(), buf.size());
    if (got <= 0) {
      control_in_ = -1;  // EOF: no more control input
    } else {
      control_pending_.append(buf.data(), static_cast<std::size_t>(got));
      for (auto nl = control_pending_.find('\n'); nl != std::string::npos;
           nl = control_pending_.find('\n')) {
        const std::string line = control_pending_.substr(0, nl);
        control_pending_.erase(0, nl + 1);
        std::string out;
        for (const auto& l : execute(line)) out += l + "\n";
        out += ".\n";
        if (control_out_ >= 0 && ::write(control_out_, out.data(), out.size()) < 0)
          control_out_ = -1;
      }
    }
  }
  const bool alter_ready = ready(alter_ix);
  if (alter_ready && !want_alter) {
    std::array<std::uint8_t, 512> buf{};
    const IoResult got = alter_.read_some(buf, 0);
    if (got.status == IoStatus::kOk)
      feed_alter_bytes({buf.data(), got.bytes}, rt::real_clock().now(), nullptr, nullptr);
  }
  return alter_ready;
}

void ValSimulator::service(rt::Nanos wait) {
  const rt::Nanos end = rt::real_clock().now() + wait;
  do {
    poll_until(end, false);
  } while (rt::real_clock().now() < end && !quit_ && !active_);  // a session started: cycle now
}

void ValSimulator::service_line(SerialLine& line, std::string& pending, int) {
  std::array<std::uint8_t, 256> buf{};
  const IoResult got = line.read_some(buf, 0);
  if (got.status == IoStatus::kClosed) {
    line.close();
    return;
  }
  if (got.status != IoStatus::kOk) return;
  pending.append(reinterpret_cast<const char*>(buf.data()), got.bytes);
  for (auto cr = pending.find_first_of("\r\n"); cr != std::string::npos;
       cr = pending.find_first_of("\r\n")) {
    const std::string cmd = pending.substr(0, cr);
    pending.erase(0, cr + 1);
    if (cmd.empty()) continue;
    std::string out = cmd + "\r\n";
    for (const auto& l : execute(cmd)) out += l + "\r\n";
    out += ".";
    (void)line.write_all({reinterpret_cast<const std::uint8_t*>(out.data()), out.size()},
                         kWriteTimeout);
  }
}

// ---- ALTER messages ----

void ValSimulator::send_message(const Message& m) {
  std::array<std::uint8_t, kMaxFramedMessage> frame{};
  const EncodeResult e = encode_framed(m, frame);
  if (e.ok() && alter_.is_open()) (void)alter_.write_all({frame.data(), e.size}, kWriteTimeout);
}

bool ValSimulator::handshake(AlterMode mode) {
  decoder_.reset();
  send_message(AlterStart{mode});
  // Real time: VAL's own rule (no acknowledgement in time ends the program). Lock-step: no
  // real-time wait decides anything; the acknowledgement is awaited while the host lives.
  const bool lockstep = mode_ == TimingMode::kLockStep;
  rt::Nanos end =
      rt::real_clock().now() + (lockstep ? config_.lockstep_liveness_poll : config_.ack_timeout);
  std::array<std::uint8_t, 256> buf{};
  for (;;) {
    if (rt::real_clock().now() >= end) {
      if (!lockstep || !peer_alive_()) break;
      end = rt::real_clock().now() + config_.lockstep_liveness_poll;
    }
    const IoResult got = alter_.read_some(buf, end - rt::real_clock().now());
    if (got.status == IoStatus::kClosed) return false;
    if (got.status != IoStatus::kOk) continue;
    for (std::size_t i = 0; i < got.bytes; ++i) {
      if (decoder_.feed(buf[i]) != FrameDecoder::Event::kFrame) continue;
      const ParseResult p = parse_message(decoder_.frame());
      const auto* ack = std::get_if<Ack>(&p.message);
      if (p.ok() && ack != nullptr && ack->mode == mode) return true;
      ++stats_.bad_messages;
    }
  }
  return false;
}

void ValSimulator::feed_alter_bytes(std::span<const std::uint8_t> bytes, rt::Nanos read_time,
                                    PathReply* reply, rt::Nanos* arrival) {
  const rt::Nanos bt = config_.alter.byte_time();
  for (std::uint8_t b : bytes) {
    last_arrival_ = std::max(read_time, last_arrival_) + bt;
    ++reply_frame_bytes_;
    const FrameDecoder::Event ev = decoder_.feed(b);
    if (ev == FrameDecoder::Event::kRejected) {
      last_bad_ = true;
      reply_frame_bytes_ = 0;
    }
    if (ev != FrameDecoder::Event::kFrame) continue;
    const std::size_t frame_bytes = reply_frame_bytes_;
    reply_frame_bytes_ = 0;
    const ParseResult p = parse_message(decoder_.frame());
    if (!p.ok()) {
      ++stats_.bad_messages;
      last_bad_ = true;
      continue;
    }
    if (std::holds_alternative<HostException>(p.message) && active_) {
      ++stats_.host_exceptions;
      end_session(AbortCode::kProgramStopped);
      continue;
    }
    const auto* r = std::get_if<PathReply>(&p.message);
    if (r != nullptr && reply != nullptr && active_ && r->seq == seq_ && arrival != nullptr &&
        *arrival < 0) {
      *reply = *r;
      *arrival =
          mode_ == TimingMode::kRealTime ? last_arrival_ : static_cast<rt::Nanos>(frame_bytes);
      reply_frame_bytes_seen_ = frame_bytes;
      continue;
    }
    ++stats_.stale_replies;
  }
  stats_.rx = decoder_.stats();
}

// ---- one ALTER cycle ----

void ValSimulator::write_junk(std::uint64_t cycle) {
  std::vector<std::uint8_t> junk;
  if (const Fault* g = faults_.find(FaultKind::kGarbage, cycle)) {
    for (int i = 0; i < static_cast<int>(g->arg); ++i) {
      junk_seed_ ^= junk_seed_ << 13;
      junk_seed_ ^= junk_seed_ >> 7;
      junk_seed_ ^= junk_seed_ << 17;
      junk.push_back(static_cast<std::uint8_t>(junk_seed_ % 0xFF));  // never 0xFF: no false start
    }
  }
  if (const Fault* o = faults_.find(FaultKind::kOversize, cycle)) {
    std::vector<std::uint8_t> data(static_cast<std::size_t>(o->arg), 0x41);
    junk.resize(junk.size() + framed_size(data));
    (void)encode_frame(data, std::span<std::uint8_t>(junk).last(framed_size(data)));
  }
  if (!junk.empty()) (void)alter_.write_all(junk, 10 * rt::kNanosPerSecond);
}

void ValSimulator::send_request(rt::Nanos t0) {
  Pose pose = arm_->pose();
  pose.rx = wrap_angle(pose.rx);
  pose.ry = wrap_angle(pose.ry);
  pose.rz = wrap_angle(pose.rz);
  std::uint8_t status = kStatusMoving;
  if (repeat_) status |= kStatusLastLate;
  if (last_bad_) status |= kStatusLastBad;
  last_bad_ = false;
  std::array<std::uint8_t, kMaxFramedMessage> frame{};
  const EncodeResult e =
      encode_framed(PathRequest{repeat_, seq_, last_applied_, status, pose}, frame);
  write_junk(cycle_);
  request_intact_ = false;  // until it is written whole: the host cannot answer it otherwise
  if (!e.ok() || faults_.find(FaultKind::kDrop, cycle_) != nullptr) return;
  std::size_t n = e.size;
  last_request_bytes_ = n;
  request_intact_ = true;
  if (faults_.find(FaultKind::kBadCheck, cycle_) != nullptr) {
    frame[n - 1] ^= 0x5A;
    request_intact_ = false;
  }
  if (faults_.find(FaultKind::kTruncate, cycle_) != nullptr) {
    n /= 2;
    request_intact_ = false;
  }
  ++stats_.requests;
  if (repeat_) ++stats_.repeats;
  const rt::Nanos bt = config_.alter.byte_time();
  if (mode_ == TimingMode::kRealTime && bt > 0) {
    // Each byte leaves when it would have arrived at `baud`. Bytes already due go out
    // together, so a slow wake-up costs one late chunk, not one late byte after another.
    std::size_t sent = 0;
    while (sent < n) {
      const rt::Nanos due = t0 + static_cast<rt::Nanos>(sent + 1) * bt;
      if (due > clock_.now()) (void)clock_.sleep_until(due);
      const rt::Nanos now = clock_.now();
      std::size_t upto = sent + 1;
      while (upto < n && t0 + static_cast<rt::Nanos>(upto + 1) * bt <= now) ++upto;
      if (upto == n) drop_replies_before_request_end();
      (void)alter_.write_all({&frame[sent], upto - sent}, kWriteTimeout);
      sent = upto;
    }
  } else {
    (void)alter_.write_all({frame.data(), n}, kWriteTimeout);
  }
  request_done_ = clock_.now();
}

// Bytes already waiting before the request's last byte goes out were sent before the host
// could have read that request: a late reply to the one before (its reply window closed
// before its bytes came in). Read now, they are stale; read after the request, their seq
// would pass them off as the answer to this repeat, and a second late reply would go unseen.
void ValSimulator::drop_replies_before_request_end() {
  std::array<std::uint8_t, 512> buf{};
  bool dropped = false;
  for (;;) {
    const IoResult got = alter_.read_some(buf, 0);
    if (got.status != IoStatus::kOk || got.bytes == 0) break;
    feed_alter_bytes({buf.data(), got.bytes}, clock_.now(), nullptr, nullptr);
    dropped = true;
  }
  // The rest of a frame cut in two by this read is stale as well: start hunting afresh.
  if (dropped && decoder_.in_frame()) {
    decoder_.reset();
    reply_frame_bytes_ = 0;
    ++stats_.stale_replies;
  }
}

// Real time, as a fair witness: VAL judges the reply on its own time, a clock that stops
// whenever VAL itself could not run - a wait that woke after its own timer was due (a stalled
// CPU), a wake-up that waited for a CPU (the thread's run delay), a gap between two steps of
// its own. The wait is sliced (kSlice) so a stall is measured to within a slice; it lasts
// until the deadline in VAL's own time, and the reply's bytes are timed on it.
bool ValSimulator::await_reply_real(rt::Nanos t0, rt::Nanos deadline, PathReply& reply) {
  constexpr rt::Nanos kSlice = rt::kNanosPerMilli;
  constexpr rt::Nanos kStepSlack = 200 * rt::kNanosPerMicro;  // VAL's own work between waits
  if (!run_delay_) run_delay_.emplace();                      // on the thread that runs the cycles
  rt::Nanos arrival = -1;
  rt::Nanos lost = 0;             // VAL's own lateness since its request's last byte
  rt::Nanos due = request_done_;  // when VAL should be running again
  reply_frame_bytes_ = decoder_.in_frame() ? reply_frame_bytes_ : 0;
  std::array<std::uint8_t, 512> buf{};
  while (active_ && arrival < 0) {
    rt::Nanos now = rt::real_clock().now();
    lost += std::max<rt::Nanos>(0, now - due - kStepSlack);
    const rt::Nanos own_now = now - lost;
    if (own_now >= deadline) break;
    const rt::Nanos slice_end = now + std::min(kSlice, deadline - own_now);
    const rt::Nanos delay_before = run_delay_->read();
    const bool ready = poll_until(slice_end, true);
    now = rt::real_clock().now();
    const rt::Nanos waited_for_cpu = std::max<rt::Nanos>(0, run_delay_->read() - delay_before);
    const rt::Nanos past_timer = std::max<rt::Nanos>(0, now - slice_end - kStepSlack);
    lost += std::max(waited_for_cpu, past_timer);
    due = now;
    if (!ready) continue;
    const IoResult got = alter_.read_some(buf, 0);
    if (got.status == IoStatus::kOk) {
      feed_alter_bytes({buf.data(), got.bytes}, now - lost, &reply, &arrival);
    }
    due = rt::real_clock().now();
  }
  reply_lag_ = lost;
  timing_.request_written = request_done_ - t0;
  timing_.deadline = deadline - t0;
  timing_.own_lag = lost;
  stats_.sim_lag_max = std::max(stats_.sim_lag_max, lost);
  if (arrival < 0) {
    if (missed_since_ < 0) missed_since_ = request_done_;  // (own time: nothing lost yet then)
    return false;
  }
  timing_.reply_read = clock_.now() - t0;
  timing_.reply_arrival = arrival - t0;
  const rt::Nanos reply_wire = config_.alter.wire_time(reply_frame_bytes_seen_);
  timing_.beyond_wire = arrival - request_done_ - reply_wire;
  if (missed_since_ >= 0) {
    // The reply to a request VAL had to repeat: how long it took through host and transport.
    timing_.missed_reply_delay = arrival - missed_since_ - reply_wire;
    stats_.late_delay_max = std::max(stats_.late_delay_max, timing_.missed_reply_delay);
    missed_since_ = -1;
  }
  const bool on_time = arrival <= deadline;
  if (on_time && arrival + lost > deadline) ++stats_.sim_lag;
  if (!on_time) stats_.late_delay_max = std::max(stats_.late_delay_max, timing_.beyond_wire);
  return on_time;
}

bool ValSimulator::await_reply(rt::Nanos t0, rt::Nanos deadline, PathReply& reply) {
  if (mode_ == TimingMode::kRealTime) return await_reply_real(t0, deadline, reply);
  const rt::Nanos sent_real = rt::real_clock().now();
  rt::Nanos wait_end = sent_real + config_.lockstep_liveness_poll;
  rt::Nanos arrival = -1;
  reply_frame_bytes_ = decoder_.in_frame() ? reply_frame_bytes_ : 0;
  std::array<std::uint8_t, 512> buf{};
  while (active_ && arrival < 0) {
    if (rt::real_clock().now() >= wait_end) {
      // Lock-step: a host slow in real time is waited for; only a host that is gone, or one
      // that got no request it could answer (dropped, corrupt, truncated), is not.
      if (!request_intact_ || !peer_alive_()) break;
      wait_end = rt::real_clock().now() + config_.lockstep_liveness_poll;
    }
    if (!poll_until(wait_end, true)) continue;
    const IoResult got = alter_.read_some(buf, 0);
    if (got.status == IoStatus::kOk) {
      feed_alter_bytes({buf.data(), got.bytes}, rt::real_clock().now(), &reply, &arrival);
    }
  }
  timing_.request_written = 0;
  timing_.deadline = deadline - t0;
  if (arrival < 0) return false;
  timing_.reply_read = rt::real_clock().now() - sent_real;
  // Lock-step: simulated arrival = t0 + W(request) + W(reply). The host's real turnaround is
  // not charged: on a loaded machine pty delivery alone can take tens of milliseconds, and a
  // simulated campaign must give the same result however busy the machine is. Deadline
  // behaviour (late replies, repeats, aborts) is exercised on the real clock.
  const rt::Nanos sim_arrival = t0 + config_.alter.wire_time(kNominalRequestFrame) +
                                config_.alter.wire_time(static_cast<std::size_t>(arrival));
  timing_.reply_arrival = sim_arrival - t0;
  return sim_arrival <= deadline;
}

CycleResult ValSimulator::run_cycle() {
  if (!active_) return CycleResult::kIdle;
  rt::Nanos t0 = clock_.now();
  if (mode_ == TimingMode::kRealTime) {
    // Serve the supervisor while waiting; the last 2 ms are a plain absolute sleep.
    while (active_ && clock_.now() < next_t0_ - 2 * rt::kNanosPerMilli) {
      poll_until(next_t0_ - 2 * rt::kNanosPerMilli, false);
    }
    if (!active_) return CycleResult::kIdle;
    (void)clock_.sleep_until(next_t0_);
    // A cycle starts when VAL starts sending. If the simulator itself woke late, the cycle
    // starts then (counted), never in a burst of back-dated cycles.
    t0 = std::max(next_t0_, clock_.now());
    if (t0 - next_t0_ > config_.alter.period / 10) ++stats_.late_starts;
  }
  ++cycle_;
  ++stats_.cycles;
  timing_ = {};
  next_t0_ = t0 + config_.alter.period;
  if (faults_.find(FaultKind::kBreak, cycle_) != nullptr) {
    alter_.close();
    stats_.line_closed = rt::real_clock().now();
    active_ = false;
    return CycleResult::kLineBroken;
  }
  if (faults_.find(FaultKind::kJoint, cycle_) != nullptr)
    return end_session(AbortCode::kJointMotion);
  if (faults_.find(FaultKind::kEStop, cycle_) != nullptr) return end_session(AbortCode::kEStop);
  if (faults_.silent_at(cycle_)) return CycleResult::kSilent;
  rt::Nanos squeeze = 0;
  if (const Fault* s = faults_.find(FaultKind::kSqueeze, cycle_)) squeeze = rt::from_millis(s->arg);
  // The reply is due one period after t0. When the simulator's own byte pacing lagged (its
  // wake-ups, not the wire), the lag is not charged to the host: the deadline then follows
  // the request's actual last byte, W(request) after its own t0.
  request_done_ = t0 + config_.alter.wire_time(kNominalRequestFrame);
  send_request(t0);
  const rt::Nanos planned_end =
      t0 + config_.alter.byte_time() * static_cast<rt::Nanos>(last_request_bytes_);
  const rt::Nanos lag =
      mode_ == TimingMode::kRealTime ? std::max<rt::Nanos>(0, request_done_ - planned_end) : 0;
  PathReply reply;
  const bool on_time = await_reply(t0, t0 + lag + config_.alter.period - squeeze, reply);
  return finish_cycle(on_time, reply);
}

CycleResult ValSimulator::finish_cycle(bool on_time, const PathReply& reply) {
  if (!active_) return CycleResult::kAborted;  // ABORT or a host exception during the wait
  CycleResult result = CycleResult::kApplied;
  if (on_time) {
    Increment step = reply.values;
    if (mode_alter_.accumulation == Accumulation::kNonCumulative) {
      const auto now = reply.values.values(), before = last_offset_.values();
      std::array<double, 6> d{};
      for (std::size_t i = 0; i < 6; ++i) d[i] = now[i] - before[i];
      step = Increment::from(d);
    }
    const double lin = std::max({std::abs(step.dx), std::abs(step.dy), std::abs(step.dz)});
    const double ang = std::max({std::abs(step.drx), std::abs(step.dry), std::abs(step.drz)});
    if (lin > config_.max_linear_step || ang > config_.max_angle_step) {
      return end_session(AbortCode::kValueOutOfRange);
    }
    arm_->apply(reply.values, mode_alter_);
    last_offset_ = reply.values;
    history_.push_back({stats_.sessions, cycle_, reply.seq, reply.flags, reply.values});
    ++stats_.applied;
    last_applied_ = seq_;
    seq_ = next_seq(seq_);
    late_streak_ = 0;
    repeat_ = false;
  } else {
    ++stats_.late;
    if (++late_streak_ >= 2 && !config_.never_abort) return end_session(AbortCode::kReplyTimeout);
    repeat_ = true;
    result = CycleResult::kLate;
  }
  if (cycle_limit_ != 0 && cycle_ >= cycle_limit_) return end_session(std::nullopt);
  return result;
}

CycleResult ValSimulator::end_session(std::optional<AbortCode> abort) {
  active_ = false;
  missed_since_ = -1;  // a reply still owed belongs to this session
  if (abort) {
    send_message(Abort{*abort, seq_, last_applied_});
    stats_.abort_written = rt::real_clock().now();
    ++stats_.aborts;
    stats_.last_abort = abort;
    return CycleResult::kAborted;
  }
  send_message(NoAlter{last_applied_});
  ++stats_.noalters;
  return CycleResult::kEnded;
}

std::string ValSimulator::status_line() const {
  char buf[768];
  const FrameStats& rx = stats_.rx;
  std::snprintf(
      buf, sizeof buf,
      "STATUS state=%s cycle=%llu sessions=%llu cycles=%llu requests=%llu repeats=%llu "
      "applied=%llu late=%llu aborts=%llu noalters=%llu stale=%llu bad_messages=%llu "
      "rx_frames=%llu rx_garbage=%llu rx_bad_check=%llu rx_bad_escape=%llu "
      "rx_oversize=%llu rx_truncated=%llu late_starts=%llu sim_lag=%llu sim_lag_max_us=%lld "
      "late_delay_max_us=%lld last_abort=%d abort_written_ns=%lld line_closed_ns=%lld",
      active_ ? "alter" : "idle", static_cast<unsigned long long>(cycle_),
      static_cast<unsigned long long>(stats_.sessions),
      static_cast<unsigned long long>(stats_.cycles),
      static_cast<unsigned long long>(stats_.requests),
      static_cast<unsigned long long>(stats_.repeats),
      static_cast<unsigned long long>(stats_.applied), static_cast<unsigned long long>(stats_.late),
      static_cast<unsigned long long>(stats_.aborts),
      static_cast<unsigned long long>(stats_.noalters),
      static_cast<unsigned long long>(stats_.stale_replies),
      static_cast<unsigned long long>(stats_.bad_messages),
      static_cast<unsigned long long>(rx.frames), static_cast<unsigned long long>(rx.garbage_bytes),
      static_cast<unsigned long long>(rx.bad_check), static_cast<unsigned long long>(rx.bad_escape),
      static_cast<unsigned long long>(rx.oversize), static_cast<unsigned long long>(rx.truncated),
      static_cast<unsigned long long>(stats_.late_starts),
      static_cast<unsigned long long>(stats_.sim_lag),
      static_cast<long long>(stats_.sim_lag_max / 1000),
      static_cast<long long>(stats_.late_delay_max / 1000),
      stats_.last_abort ? static_cast<int>(*stats_.last_abort) : 0,
      static_cast<long long>(stats_.abort_written), static_cast<long long>(stats_.line_closed));
  return buf;
}

}  // namespace rac::val
