#pragma once
// MotionPort over the ALTER scheduler: a move is one sequence-numbered command into the
// scheduler's command channel, then a wait (on the cell's clock) for the completion that
// VAL's "last applied" field confirms.
//
// Thread rule: one thread (the NNC worker) uses a port; it is the only producer of the
// command channel, the only consumer of the completion channel and the only reader of the
// link-status mailbox.
#include <cstdint>

#include "rt/cell/alter/alter_types.hpp"
#include "rt/cell/insertion/cell_ports.hpp"
#include "rt/cell/safety/safety.hpp"
#include "rt/core/clock.hpp"
#include "rt/core/mailbox.hpp"
#include "rt/core/spsc_channel.hpp"

namespace rac::cell {

class AlterMotionPort final : public MotionPort {
 public:
  /// @param confirm_timeout how long VAL may take to confirm a move before the link counts as
  ///        lost (a few ALTER periods)
  AlterMotionPort(rt::SpscChannel<MotionCommand>& commands,
                  rt::SpscChannel<MotionCompletion>& completions,
                  rt::Mailbox<LinkStatus>& status, Safety& safety, rt::Clock& clock,
                  rt::Nanos confirm_timeout);

  std::optional<Pose> move(const Pose& increment) override;
  Pose pose() override;

  /// Waits until the link is active (an ALTER session is running), up to `timeout`.
  bool wait_for_link(rt::Nanos timeout);
  /// The latest link status (the caller is the mailbox's one reader).
  const LinkStatus& status() { return status_.read(); }
  [[nodiscard]] std::uint64_t moves() const noexcept { return next_seq_ - 1; }
  [[nodiscard]] std::uint64_t clamped() const noexcept { return clamped_; }

 private:
  rt::SpscChannel<MotionCommand>& commands_;
  rt::SpscChannel<MotionCompletion>& completions_;
  rt::Mailbox<LinkStatus>& status_;
  Safety& safety_;
  rt::Clock& clock_;
  rt::Nanos confirm_timeout_;
  std::uint64_t next_seq_ = 1;
  std::uint64_t clamped_ = 0;
};

/// VAL's pose as the cell's 6-vector [mm, deg].
Pose to_pose(const val::Pose& p);

}  // namespace rac::cell
