#pragma once
// What the insertion procedure needs from the cell, as two small interfaces. The controller
// implements them over the real loops (the sampler's steady capture, the ALTER scheduler's
// command and completion channels); the procedure itself knows no thread, device or clock
// beyond these, so one insertion step can be run and checked on its own.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "nnc/wrench.hpp"
#include "rt/cell/arm/arm_pose.hpp"

namespace rac::cell {

using Wrench = nnc::Wrench;  // fx fy fz [lb], mx my mz [lb·in]

/// The spatial pattern after a move: the steady wrench, its spread over the capture window,
/// and the largest force magnitude seen while the arm moved (the sampler watches every sample).
struct SteadyReading {
  Wrench wrench = Wrench::Zero();
  Wrench spread = Wrench::Zero();
  bool steady = true;              // spread within the configured bound
  double peak_during_move_lb = 0;  // max |F| over the move and the settle time
};

class SensorPort {
 public:
  virtual ~SensorPort() = default;
  /// Tares the sensor in free space. @return how far the bias had moved since the previous
  /// tare (the free-space reading just before this one), or nullopt when the sensor could not
  /// be tared (fault, timeout).
  virtual std::optional<Wrench> bias() = 0;
  /// Waits the settle time, then captures the spatial pattern. nullopt on a sensor fault or
  /// when safety stopped the cell while waiting.
  virtual std::optional<SteadyReading> read_steady() = 0;
};

class MotionPort {
 public:
  virtual ~MotionPort() = default;
  /// Sends one increment through ALTER and waits until VAL confirms it applied it.
  /// @return VAL's pose after the move, or nullopt when the move could not be made (safe
  /// state, link down, timeout).
  virtual std::optional<Pose> move(const Pose& increment) = 0;
  /// VAL's latest pose.
  virtual Pose pose() = 0;
};

/// Simulation only: the contact state the simulator reports (for traces); "" on hardware.
class ContactProbe {
 public:
  virtual ~ContactProbe() = default;
  virtual std::string contact_state() = 0;
};

}  // namespace rac::cell
