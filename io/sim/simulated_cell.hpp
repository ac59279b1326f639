#pragma once
// The physical cell behind the simulated VAL II controller: the PUMA's true pose, its motion
// errors, the parts and their contact, and the sensor physics that feeds the JR3 DSP.
//
// It plugs into rac::val::ValSimulator as its ArmModel: every ALTER reply VAL applies becomes
// a commanded increment (world frame, from VAL's own integration of the reply in its mode);
// the PUMA executes it with its errors (puma_motion.hpp); the contact model loads the peg
// from the previous state (friction is path dependent); the new static wrench goes to the
// sensor physics as a move event. pose() is VAL's belief: the commanded path from the start
// pose, never the truth.
//
// Frames: VAL's world frame has its origin at the nominal centre of the hole's top face (where
// the cell was taught), Z up; the hole's real position differs from it by the PLACE offset.
// After PLACE dx dy drz (or HOME), VAL believes the tip is at (0, 0, start_height, 0, 0, 0);
// the truth is (dx, dy, start_height, 0, 0, drz) plus the arm's repeatability, so the controller
// cannot read the offset from VAL's pose.
//
// Supervisor commands it adds (command_hook(), documented beside VAL's):
//   PARTS <name>          change the parts (config/cell/<name>.toml); idle only
//   PLACE <dx> <dy> <drz> the peg at this offset from the hole [mm, mm, deg], at the start
//                         height, in free space; idle only
//   HOME                  back to the start height above the current placement; idle only
//   TRUTH                 (simulation only) the true tip pose and the contact state
//   SENSOR <fault>        (simulation only) a run-time fault of the JR3 DSP: FREEZE [ms],
//                         SATURATE <axis> [ms], DRIFT <lb> [axis], CLEAR
//                         (dsp_fault_injector.hpp); allowed during ALTER
//
// Thread rules: ArmModel methods and the command hook run on the ValSimulator's thread.
// Sensor events and SENSOR faults go to the sensor thread through lock-free SPSC channels;
// sample() and dsp_faults().before_sample() must be called only from that one thread (it owns
// the SensorPhysics and the DSP). apply() allocates nothing;
// PARTS allocates (a new contact model) and is refused during ALTER.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "io/sim/cell_config.hpp"
#include "io/sim/contact_model.hpp"
#include "io/sim/dsp_fault_injector.hpp"
#include "io/sim/parts.hpp"
#include "io/sim/puma_motion.hpp"
#include "io/sim/sensor_physics.hpp"
#include "io/val/sim/arm_model.hpp"
#include "rt/core/spsc_channel.hpp"

namespace rac::sim {

/// A change of the static wrench for the sensor thread.
struct SensorEvent {
  Wrench contact;                                          ///< tool frame [lb, lb·in]
  Eigen::Vector3d motion_mm = Eigen::Vector3d::Zero();     ///< the true move (world)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< the peg's actual orientation
  bool move = false;     ///< a move (ring, impact) or a placement (static)
  bool powered = false;  ///< ALTER running (arm servo powered)
};

class SimulatedCell final : public val::ArmModel {
 public:
  /// @throw ConfigError when the parts cannot be loaded.
  SimulatedCell(const std::filesystem::path& config_dir, const std::string& parts,
                const CellConfig& config, std::uint64_t seed);

  // ---- val::ArmModel (VAL's thread) ----
  void begin_alter(val::AlterMode mode) override;
  void apply(const val::Increment& values, val::AlterMode mode) override;
  [[nodiscard]] val::Pose pose() const override { return belief_.pose(); }

  /// The supervisor hook: PARTS, PLACE, HOME, TRUTH, SENSOR (see the file comment); nullopt for
  /// other verbs. `alter_active` refuses scenario changes during ALTER.
  std::optional<std::vector<std::string>> command(std::string_view verb, std::string_view args,
                                                  bool alter_active);

  /// Sensor thread: the next raw 8 kHz sample (lb, lb·in), after applying pending events.
  [[nodiscard]] Wrench6 sample() noexcept;

  /// Places the peg (the PLACE command's effect). Not RT.
  void place(double dx_mm, double dy_mm, double drz_deg);
  void home();
  /// @throw ConfigError
  void set_parts(const std::string& name);

  [[nodiscard]] const Pose6& truth() const noexcept { return truth_; }
  [[nodiscard]] const ContactResult& contact() const noexcept { return model_->result(); }
  [[nodiscard]] const PartsConfig& parts() const noexcept { return model_->parts(); }
  /// The SENSOR command's faults: call before_sample(dsp) before every DSP step (sensor thread).
  DspFaultInjector& dsp_faults() noexcept { return dsp_faults_; }
  /// Events dropped because the sensor thread fell behind (should stay 0).
  [[nodiscard]] std::uint64_t dropped_events() const noexcept { return dropped_; }

 private:
  void publish(bool move, const Eigen::Vector3d& motion) noexcept;
  Pose6 start_pose(double dx, double dy, double drz);

  std::filesystem::path config_dir_;
  CellConfig config_;
  std::unique_ptr<ContactModel> model_;
  PumaMotion puma_;
  SensorPhysics sensor_;  // owned by the sensor thread after start
  val::PoseIntegrator belief_;
  Pose6 truth_;
  double place_dx_ = 0.0, place_dy_ = 0.0, place_drz_ = 0.0;
  bool powered_ = false;
  std::mt19937_64 placement_rng_;
  rt::SpscChannel<SensorEvent> events_{256};
  DspFaultInjector dsp_faults_;
  std::uint64_t dropped_ = 0;
};

}  // namespace rac::sim
