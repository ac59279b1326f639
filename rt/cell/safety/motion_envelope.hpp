#pragma once
// The motion envelope: a workspace box around an insertion's start pose that no increment may
// leave, whatever the learning profile or the knowledge base asks for. A learnt category that
// captured the free-space pattern once drove the arm X+ ~390 times at 8 mm above the block,
// ~157 mm from its start (issue 14): on a real cell, a collision. The envelope is checked on
// every increment before it is sent (AlterMotionPort::move), on the pose VAL would reach after
// the scheduler's per-cycle clamp, and a breach is its own safety cause (kMotionEnvelope).
//
// The box, relative to the start pose: |dx| and |dy| each <= lateral_mm (a box, not a circle,
// so that the per-axis clamp can only shorten an increment toward the inside), dz within
// [-down_mm, +up_mm], and the total rotation sqrt(drx² + dry² + drz²) <= rotation_deg.
//
// Thread rule: one thread (the NNC worker) sets the origin and checks. check() is
// allocation-free, lock-free and noexcept (tests/cell/safety/test_motion_envelope.cpp counts).
#include <cstdint>
#include <optional>

#include "rt/cell/arm/arm_pose.hpp"

namespace rac::cell {

struct EnvelopeConfig {
  double lateral_mm = 15;    // exploration searches up to 8 mm around the start
  double up_mm = 10;         // above the start height (8 mm over the block by default)
  double down_mm = 30;       // start height + end depth = 20 mm, plus a margin
  double rotation_deg = 20;  // start offsets reach ~6.3 deg about Z
};

/// Which limit a target pose breaks, and by how much it would exceed the box.
struct EnvelopeBreach {
  enum class Axis : std::uint8_t { kLateral, kUp, kDown, kRotation } axis{};
  double excursion = 0;  // the target's distance from the start on that axis [mm or deg]
  double limit = 0;      // the configured limit [mm or deg]
};

[[nodiscard]] const char* to_string(EnvelopeBreach::Axis axis) noexcept;

class MotionEnvelope {
 public:
  explicit MotionEnvelope(const EnvelopeConfig& config) noexcept : config_(config) {}

  /// The start pose of the insertion that follows. Worker thread; RT safe.
  void set_origin(const Pose& start) noexcept { origin_ = start; }
  [[nodiscard]] const Pose& origin() const noexcept { return origin_; }
  [[nodiscard]] const EnvelopeConfig& config() const noexcept { return config_; }

  /// nullopt when `target` lies inside the box, else the first limit it breaks.
  /// Allocation-free; RT safe.
  [[nodiscard]] std::optional<EnvelopeBreach> check(const Pose& target) const noexcept;

 private:
  EnvelopeConfig config_;
  Pose origin_ = Pose::Zero();
};

}  // namespace rac::cell
