#pragma once
// The simulated VAL II controller's arm: the plug-in point for the PUMA motion model.
//
// ValSimulator calls begin_alter() when an ALTER session starts, apply() once for every reply
// that arrived in time (never for a late or rejected one), and pose() to fill each request.
// The cell simulation plugs in its PUMA model (motion errors, parts); PoseIntegrator is the
// default: it applies every value exactly.
//
// Thread rule: called only from the thread that drives the ValSimulator.
#include "io/val/alter_messages.hpp"

namespace rac::val {

class ArmModel {
 public:
  ArmModel() = default;
  ArmModel(const ArmModel&) = delete;
  ArmModel& operator=(const ArmModel&) = delete;
  virtual ~ArmModel() = default;

  /// An ALTER session starts in `mode`; the nominal path is the current pose.
  virtual void begin_alter(AlterMode mode) = 0;
  /// One reply's values, on time: an increment (cumulative) or the total offset from the
  /// nominal path (non-cumulative) [mm], [deg], in the world or tool frame.
  virtual void apply(const Increment& values, AlterMode mode) = 0;
  /// Current end-effector pose as the encoders report it [mm], [deg].
  [[nodiscard]] virtual Pose pose() const = 0;
};

/// Integrates replies exactly. World frame: values add to the pose. Tool frame: the
/// translation is rotated by the current orientation (rz, ry, rx applied in that order);
/// angle values add to the angles (exact for rotations about one axis, the small-angle
/// approximation otherwise, which one ALTER increment of < 1 deg is).
class PoseIntegrator final : public ArmModel {
 public:
  explicit PoseIntegrator(Pose start = {}) noexcept : pose_(start), nominal_(start) {}
  void begin_alter(AlterMode mode) override;
  void apply(const Increment& values, AlterMode mode) override;
  [[nodiscard]] Pose pose() const override { return pose_; }
  void set_pose(const Pose& p) noexcept { pose_ = nominal_ = p; }

 private:
  Pose pose_;
  Pose nominal_;  // pose at ALTER start (the non-cumulative reference)
};

}  // namespace rac::val
