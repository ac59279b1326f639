#pragma once
// MotionPort over the ALTER scheduler: a move is one sequence-numbered command into the
// scheduler's command channel, then a wait (on the cell's clock) for the completion that
// VAL's "last applied" field confirms.
//
// Thread rule: one thread (the NNC worker) uses a port; it is the only producer of the
// command channel, the only consumer of the completion channel and the only reader of the
// link-status mailbox.
//
// Every move is checked against the motion envelope (motion_envelope.hpp) before it is sent:
// the target is VAL's present pose plus the increment as the ALTER scheduler will clamp it. A
// move that would leave the box is not sent; it trips SafetyCause::kMotionEnvelope.
#include <cstdint>
#include <optional>
#include <utility>

#include "rt/cell/alter/alter_types.hpp"
#include "rt/cell/insertion/cell_ports.hpp"
#include "rt/cell/safety/motion_envelope.hpp"
#include "rt/cell/safety/safety.hpp"
#include "rt/core/clock.hpp"
#include "rt/core/mailbox.hpp"
#include "rt/core/spsc_channel.hpp"

namespace rac::cell {

class AlterMotionPort final : public MotionPort {
 public:
  /// @param confirm_timeout how long VAL may take to confirm a move before the link counts as
  ///        lost (a few ALTER periods)
  /// @param envelope the workspace box around each insertion's start (start_envelope_here)
  /// @param max_linear_mm, max_angular_deg the scheduler's per-cycle clamp (AlterConfig)
  AlterMotionPort(rt::SpscChannel<MotionCommand>& commands,
                  rt::SpscChannel<MotionCompletion>& completions, rt::Mailbox<LinkStatus>& status,
                  Safety& safety, rt::Clock& clock, rt::Nanos confirm_timeout,
                  const EnvelopeConfig& envelope, double max_linear_mm, double max_angular_deg);

  std::optional<Pose> move(const Pose& increment) override;
  Pose pose() override;

  /// The envelope's origin becomes VAL's pose at the start of this session: call once the
  /// session runs, before the insertion's first move. The pose is taken from the first
  /// request answered after this call (the status VAL reported before it may still be the
  /// last session's end), at the first move at the latest.
  void start_envelope_here() noexcept {
    origin_pending_ = true;
    requests_at_start_ = status_.read().requests;
  }
  [[nodiscard]] const MotionEnvelope& envelope() const noexcept { return envelope_; }
  /// Sets a pending origin from a fresh pose (waits up to confirm_timeout for a request).
  /// @return false when no request came (the link is gone)
  [[nodiscard]] bool settle_origin();
  /// The breach that last refused a move since the last call, if any (and forgets it).
  [[nodiscard]] std::optional<EnvelopeBreach> take_breach() noexcept {
    return std::exchange(breach_, std::nullopt);
  }

  /// Waits until the link is active (an ALTER session is running), up to `timeout`.
  bool wait_for_link(rt::Nanos timeout);
  /// The latest link status (the caller is the mailbox's one reader).
  const LinkStatus& status() { return status_.read(); }
  [[nodiscard]] std::uint64_t moves() const noexcept { return next_seq_ - 1; }
  [[nodiscard]] std::uint64_t clamped() const noexcept { return clamped_; }

 private:
  /// The link left the active state during a move: waits (bounded) for its cause to be tripped,
  /// and trips link_lost when none came. Worker thread.
  std::nullopt_t await_link_cause(std::uint64_t seq);
  rt::SpscChannel<MotionCommand>& commands_;
  rt::SpscChannel<MotionCompletion>& completions_;
  rt::Mailbox<LinkStatus>& status_;
  Safety& safety_;
  rt::Clock& clock_;
  rt::Nanos confirm_timeout_;
  MotionEnvelope envelope_;
  double max_linear_mm_;
  double max_angular_deg_;
  std::optional<EnvelopeBreach> breach_;
  bool origin_pending_ = false;
  std::uint64_t requests_at_start_ = 0;
  std::uint64_t next_seq_ = 1;
  std::uint64_t clamped_ = 0;
};

/// VAL's pose as the cell's 6-vector [mm, deg].
Pose to_pose(const val::Pose& p);

}  // namespace rac::cell
