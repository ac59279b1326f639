#pragma once
// Quasi-static peg-in-hole contact: a rigid peg on a compliant support against a rigid block.
//
// Physics. The peg is a rigid prism (its section, body length L above the tip). It hangs from
// the arm through a 6-DOF linear spring (arm + gripper + sensor in series) whose compliance
// centre sits h = compliance_centre_mm up the peg's axis from the tip centre (a = R (0,0,h)):
// the support pulls the peg toward the commanded pose with
//   F_s = K_lin ((p_cmd + a_cmd) - (p + a)),   M_s = K_ang * rotvec(R_cmd * R^T) + a x F_s
// (h = 0: the compliance centre at the tip, Whitney's remote-centre case).
// Quasi-static: inertia is ignored, so the actual pose is the one where the support and the
// contacts balance, F_s + F_c = 0 and M_s + M_c = 0 (moments about the tip centre). The
// output wrench is the contact part F_c, M_c; at equilibrium it equals K*(actual - commanded),
// so pressing down gives fz > 0 (BRIEF's and the sign convention).
//
// Contacts (penalty with Coulomb friction). Two families of sample points, dense enough that
// corners, rims and two-point contacts appear:
//  - the peg's bottom outline (corners exactly included) against the block solid: its top
//    face, the 45° chamfer, the hole's wall and the hole's bottom;
//  - the hole's edges (the wall's top edge, and the chamfer's top edge) against the peg prism:
//    a rim under the peg's bottom face ("rim"), or against the peg's side inside the hole (the
//    second point of Whitney's two-point contact).
// A penetrating point pushes with k_n * depth along the surface normal; a tangential spring
// k_t holds it where it touched (stick) until |f_t| would exceed mu*f_n, then it slips and its
// anchor follows (return mapping). Friction depends on the path, so the model keeps its
// state (pose and anchors) between calls, and move_to() loads incrementally from the previous
// commanded pose in small substeps, solving each by Newton's method on the 6 pose unknowns.
// The penalty stiffness (default 2000 lb/mm per point) is > 100x the support's, so the
// geometry errors it adds are a few µm: small against the 0.09-0.1 mm clearance.
//
// States (see ContactState): the side contacts (peg bottom edge on the wall, hole rim on the
// peg side) decide one-point versus two-point (two side contacts with opposed normals);
// two-point contact whose friction holds (some contact sticks although the last substep pushed
// the commanded pose down) is jammed, or wedged when the rim contact is closer to the tip than mu*d
// (Whitney's lambda = l/(2 r mu) < 1, where friction alone can hold the peg with internal forces).
// Two-point contact that slips yet lets the tip descend less than 10% of the commanded descent
// is wedged too: the geometry locks it (a tilt the support will not give up) and it advances
// only by deforming the contacts (here: the penalty's elastic creep).
//
// Thread rules: one thread uses a model. Construction and reset() allocate nothing after the
// constructor; move_to() and probe_static() allocate nothing, take no lock, do no I/O: they
// may run in the simulator's physics step. Cost: ~10-50 µs per 0.4 mm increment in contact
// (see bench/sim). Failure: a substep whose Newton iteration does not converge is accepted
// with converged = false (it never throws).
#include <Eigen/Core>
#include <cstdint>
#include <string_view>
#include <vector>

#include "io/sim/parts.hpp"
#include "io/sim/pose.hpp"
#include "io/sim/section.hpp"

namespace rac::sim {

/// The support's stiffness (arm, gripper and sensor in series), BRIEF's defaults.
struct SupportStiffness {
  double linear_lb_per_mm = 15.0;
  double angular_lbin_per_deg = 30.0;  ///< twist about the peg's axis (and bending, unless set)
  /// Height of the compliance centre above the tip along the peg's axis [mm]: where the
  /// linear spring acts. 0 = at the tip (Whitney's remote centre); a real arm + gripper +
  /// sensor in series has it higher, so a tilt of the peg also strains the linear spring.
  double compliance_centre_mm = 0.0;
  /// Bending about the wrist's X and Y axes [lb·in/deg]; 0 = angular_lbin_per_deg. A wrist's
  /// twist is joint 6 alone, its bending joints 4-5 and the links behind them: they differ.
  double bending_lbin_per_deg = 0.0;
};

/// Numerical choices of the contact solver. The defaults keep the geometry error near 1 µm.
struct ContactNumerics {
  int outline_points = 192;              ///< samples on the peg's bottom outline
  int rim_points = 192;                  ///< samples on each hole edge
  double normal_stiffness = 2000.0;      ///< per point [lb/mm]
  double tangential_stiffness = 2000.0;  ///< per point [lb/mm]
  double substep_mm = 0.1;               ///< largest commanded change per loaded substep
  double substep_deg = 0.1;
  double free_step_mm = 0.5;  ///< step used to look ahead while in free space
  double free_step_deg = 0.5;
  int max_newton_iterations = 40;
  double force_tolerance_lb = 1e-4;     ///< equilibrium residual, forces
  double moment_tolerance_lbmm = 1e-3;  ///< equilibrium residual, moments
};

/// The contact state, in the order the classification tests them (documented in
/// contact_model.cpp, classify()).
enum class ContactState : std::uint8_t {
  kFree,      ///< no contact, tip above the hole's wall
  kFace,      ///< only the block's top face
  kChamfer,   ///< on the chamfer surface (perhaps also the face)
  kRim,       ///< the peg's bottom face rests on a hole edge (wall top or chamfer top)
  kOnePoint,  ///< inside the hole, touching the wall on one side
  kTwoPoint,  ///< inside the hole, opposite side contacts, sliding
  kJammed,    ///< two-point contact held by friction, lambda >= 1
  kWedged,    ///< two-point contact held by friction, lambda < 1
  kInserted,  ///< inside the hole below the chamfer, no contact
  kBottom,    ///< on the hole's bottom
};

/// "free", "face", "chamfer", "rim", "one-point", "two-point", "jammed", "wedged",
/// "inserted", "bottom".
std::string_view to_string(ContactState state) noexcept;

/// The surface a contact sample touches.
enum class Feature : std::uint8_t {
  kFace,
  kChamfer,
  kWall,
  kBottom,
  kRimUnderPeg,  ///< a hole edge against the peg's bottom face
  kRimOnSide,    ///< a hole edge against the peg's side
};

/// One active contact sample (world frame, mm and lb).
struct ContactSample {
  Eigen::Vector3d point;   ///< where the force acts
  Eigen::Vector3d force;   ///< on the peg [lb]
  Eigen::Vector3d normal;  ///< unit, on the peg, away from the block
  double normal_force;     ///< [lb]
  double height_on_peg;    ///< distance from the tip along the peg axis [mm]
  Feature feature;
  bool slipping;
};

struct ContactResult {
  Wrench wrench;        ///< contact wrench in the tool frame (the peg's), about the tip
  Wrench wrench_world;  ///< the same in world axes
  ContactState state = ContactState::kFree;
  double depth_mm = 0.0;  ///< how far the tip centre is below the top face (0 above it)
  Pose6 actual;           ///< the peg's actual pose
  int contacts = 0;       ///< active contact samples
  /// Two-point contact only: the rim contact's distance from the tip along the peg [mm]
  /// (Whitney's l); 0 otherwise.
  double rim_contact_height_mm = 0.0;
  bool converged = true;  ///< every substep met the tolerances
};

class ContactModel {
 public:
  /// Builds the sample sets (allocates; setup time).
  ContactModel(const PartsConfig& parts, const SupportStiffness& support,
               const ContactNumerics& numerics = {});

  /// Puts the peg at `commanded`, unloaded, and forgets all friction state. The pose should be
  /// in free space; if it is not, the first move_to() pushes the peg out along the shortest way.
  void reset(const Pose6& commanded) noexcept;

  /// Moves the commanded pose to `commanded` along a straight line (in x..rz), loading the
  /// contacts incrementally, and returns the equilibrium. RT-safe (no allocation, no lock).
  const ContactResult& move_to(const Pose6& commanded) noexcept;

  /// Static equilibrium for `commanded`, starting from free space straight above it (the peg
  /// descends vertically onto the pose): what `cellsim probe` prints.
  const ContactResult& probe_static(const Pose6& commanded) noexcept;

  [[nodiscard]] const ContactResult& result() const noexcept { return result_; }
  [[nodiscard]] const Pose6& commanded() const noexcept { return commanded_; }
  [[nodiscard]] const PartsConfig& parts() const noexcept { return parts_; }
  /// The active contact samples of the last equilibrium.
  [[nodiscard]] const std::vector<ContactSample>& samples() const noexcept { return samples_; }

  /// Contact evaluations (sample sweeps) so far: the solver's cost measure (benchmarks).
  [[nodiscard]] std::uint64_t evaluations() const noexcept { return evaluations_; }

  /// Changes the friction coefficient (>= 0) for later moves.
  void set_friction(double mu) noexcept { mu_ = mu; }
  [[nodiscard]] double friction() const noexcept { return mu_; }

 private:
  struct Anchor {
    bool active = false;
    bool side = false;  // rims only: the contact is on the peg's side (else its bottom face)
    Eigen::Vector3d value = Eigen::Vector3d::Zero();  // world (peg points) / peg frame (rims)
  };
  struct Evaluation;  // residual wrench and tangent stiffness at one trial pose

  void evaluate(const Eigen::Vector3d& p, const Eigen::Matrix3d& r, Evaluation& out,
                bool record) noexcept;
  void add_contact(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                   const Eigen::Vector3d& normal2, double depth, const Eigen::Vector3d& slip,
                   double height, Feature feature, const Eigen::Vector3d& p, Evaluation& out,
                   bool record) noexcept;
  [[nodiscard]] bool penetrates(const Eigen::Vector3d& p, const Eigen::Matrix3d& r) noexcept;
  bool newton(const Eigen::Vector3d& p_cmd, const Eigen::Matrix3d& r_cmd) noexcept;
  bool solve_substep(const Pose6& from, const Pose6& to, int halvings) noexcept;
  void classify() noexcept;

  PartsConfig parts_;
  Section peg_;
  Section hole_;
  ContactNumerics numerics_;
  double k_lin_;      // [lb/mm]
  double k_ang_;      // twist [lb·mm/rad]
  double k_bend_;     // bending about the wrist's X/Y [lb·mm/rad]
  double centre_mm_;  // compliance centre above the tip [mm]
  double mu_;

  std::vector<Eigen::Vector3d> peg_points_;  // bottom outline, peg frame
  std::vector<Eigen::Vector3d> rim_points_;  // hole edges, world frame
  std::vector<bool> rim_is_wall_top_;        // wall's top edge (else the chamfer's top edge)
  std::vector<Anchor> peg_anchors_;
  std::vector<Anchor> rim_anchors_;
  std::vector<ContactSample> samples_;  // reserved for every point: never reallocates

  Pose6 commanded_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();  // actual pose
  Eigen::Matrix3d r_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_start_ = Eigen::Vector3d::Zero();  // actual pose at the substep's start
  Eigen::Matrix3d r_start_ = Eigen::Matrix3d::Identity();
  bool moved_ = false;  // the last move changed the commanded pose
  bool pushed_in_ = false;
  double advance_ = 1.0;           // tip descent / commanded descent in the last substep
  std::uint64_t evaluations_ = 0;  // the last substep moved the commanded pose down (insertion)
  ContactResult result_;
};

}  // namespace rac::sim
