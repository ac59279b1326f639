#include "rt/cell/controller/alter_motion_port.hpp"

#include <algorithm>

namespace rac::cell {
namespace {
// How often the worker looks at the completion channel while it waits. On the simulated
// clock this is also the worker's tick as a lock-step participant.
constexpr rt::Nanos kPoll = rt::kNanosPerMilli;

// The increment as the ALTER scheduler will send it (its per-component clamp).
Pose as_clamped(const Pose& increment, double max_linear, double max_angular) noexcept {
  Pose out;
  for (int i = 0; i < 6; ++i) {
    const double limit = i < 3 ? max_linear : max_angular;
    out[i] = std::clamp(increment[i], -limit, limit);
  }
  return out;
}
// Requests VAL may make after a command is posted before it is taken as lost (10 periods).
constexpr std::uint64_t kConfirmRequests = 10;
// How long the worker waits for the sampler thread to trip the cause of a link that left the
// active state (it does so on its next cycle: 1 ms on the lock-step clock, 0.125 ms on the
// real one) before it calls the link lost itself.
constexpr rt::Nanos kLinkCauseWait = 20 * rt::kNanosPerMilli;
}  // namespace

Pose to_pose(const val::Pose& p) {
  Pose out;
  out << p.x, p.y, p.z, p.rx, p.ry, p.rz;
  return out;
}

AlterMotionPort::AlterMotionPort(rt::SpscChannel<MotionCommand>& commands,
                                 rt::SpscChannel<MotionCompletion>& completions,
                                 rt::Mailbox<LinkStatus>& status, Safety& safety, rt::Clock& clock,
                                 rt::Nanos confirm_timeout, const EnvelopeConfig& envelope,
                                 double max_linear_mm, double max_angular_deg)
    : commands_(commands),
      completions_(completions),
      status_(status),
      safety_(safety),
      clock_(clock),
      confirm_timeout_(confirm_timeout),
      envelope_(envelope),
      max_linear_mm_(max_linear_mm),
      max_angular_deg_(max_angular_deg) {}

bool AlterMotionPort::settle_origin() {
  if (!origin_pending_) return true;
  const rt::Nanos give_up = clock_.now() + confirm_timeout_;
  while (status_.read().requests <= requests_at_start_) {
    if (clock_.now() >= give_up || !clock_.sleep_until(clock_.now() + kPoll)) return false;
  }
  envelope_.set_origin(pose());
  origin_pending_ = false;
  return true;
}

std::optional<Pose> AlterMotionPort::move(const Pose& increment) {
  if (!safety_.motion_allowed()) return std::nullopt;
  if (!settle_origin()) {
    safety_.trip(SafetyCause::kLinkLost, clock_.now(), 0);
    return std::nullopt;
  }
  const Pose target = pose() + as_clamped(increment, max_linear_mm_, max_angular_deg_);
  if (const auto breach = envelope_.check(target)) {
    breach_ = breach;
    safety_.trip(SafetyCause::kMotionEnvelope, clock_.now(), breach->excursion);
    return std::nullopt;
  }
  // Completions of earlier moves that timed out are stale now: drop them.
  while (completions_.try_pop()) {
  }
  const std::uint64_t seq = next_seq_++;
  MotionCommand cmd{seq, val::Increment{increment[0], increment[1], increment[2], increment[3],
                                        increment[4], increment[5]}};
  if (!commands_.try_push(cmd)) return std::nullopt;  // never happens: one command at a time
  // Lost after confirm_timeout if the link went on without taking it (VAL asked again and
  // again) or left the active state; while the link is active but no request at all came, the
  // ALTER side itself stalled (on this VM a CPU stops for tens of ms): wait up to 10 times
  // longer before calling it lost (the host's silence rule judges VAL meanwhile).
  const std::uint64_t requests_before = status_.read().requests;
  const rt::Nanos give_up = clock_.now() + confirm_timeout_;
  const rt::Nanos backstop = clock_.now() + 10 * confirm_timeout_;
  for (;;) {
    // The link's status is read before the completions are drained, and judged after: this
    // thread is not real-time and can wake after a long stall to find the link many requests
    // on, with the completion of its move already queued (under stress-ng that ended a good
    // insertion link_lost). Only a link that went on without confirming the move loses it.
    const bool past = clock_.now() >= give_up;
    const LinkStatus st = status_.read();
    while (auto c = completions_.try_pop()) {
      if (c->command_seq != seq) continue;
      if (c->clamped) ++clamped_;
      if (c->outcome != CompletionOutcome::kApplied) return std::nullopt;
      return to_pose(c->pose);
    }
    if (past) {
      // The link's own fault (silence, VAL's abort, a broken line) names the cause itself.
      if (st.state != LinkState::kActive) return await_link_cause(seq);
      const bool link_went_on = st.requests >= requests_before + kConfirmRequests;
      if (link_went_on || clock_.now() >= backstop) break;
    }
    if (!safety_.motion_allowed() && commands_.size_approx() > 0) return std::nullopt;
    if (!clock_.sleep_until(clock_.now() + kPoll)) return std::nullopt;
  }
  safety_.trip(SafetyCause::kLinkLost, clock_.now(), static_cast<double>(seq));
  return std::nullopt;
}

std::nullopt_t AlterMotionPort::await_link_cause(std::uint64_t seq) {
  // The link's own fault (silence, VAL's abort or e-stop, a broken line) names the cause; the
  // sampler thread trips it on its next cycle. Without this wait the insertion could see the
  // link gone before the trip and end "stopped" with no cause at all.
  const rt::Nanos until = clock_.now() + kLinkCauseWait;
  while (safety_.motion_allowed() && clock_.now() < until) {
    if (!clock_.sleep_until(clock_.now() + kPoll)) break;
  }
  if (safety_.motion_allowed()) {
    safety_.trip(SafetyCause::kLinkLost, clock_.now(), static_cast<double>(seq));
  }
  return std::nullopt;
}

Pose AlterMotionPort::pose() { return to_pose(status_.read().pose); }

bool AlterMotionPort::wait_for_link(rt::Nanos timeout) {
  const rt::Nanos give_up = clock_.now() + timeout;
  while (clock_.now() < give_up) {
    if (status_.read().state == LinkState::kActive) return true;
    if (!clock_.sleep_until(clock_.now() + kPoll)) return false;
  }
  return false;
}

}  // namespace rac::cell
