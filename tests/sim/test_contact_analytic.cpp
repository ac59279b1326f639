// The contact model against closed-form quasi-static results, each case also mirrored.
//
// Sources:
//  [W82] D. E. Whitney, "Quasi-static assembly of compliantly supported rigid parts", ASME J.
//        Dynamic Systems, Measurement and Control 104 (1982) 65-77: the chamfer crossing, the
//        one-point/two-point transition depth l2 = c d / theta (c = (D - d)/D, clearance ratio),
//        the jamming parallelogram with lambda = l / (2 r mu), and wedging (possible when
//        theta0 > c / mu at the onset of two-point contact, i.e. lambda < 1).
//  BRIEF ("Whitney's quasi-static analysis") restates them; the sign convention is fixed here:
//  the wrench is the contact's on the peg, about the tip centre, world axes, lb and lb·in.
//  A chamfer crossing on a 45° slope with Coulomb friction mu: the contact force is
//  N (n + mu t), n = (1, 1)/sqrt2 (x toward the axis, z up), t = (-1, 1)/sqrt2 (friction up
//  the slope against the peg's slide down it), so fx / fz = (1 - mu) / (1 + mu).
//  A peg resting flat on an edge (rigid bodies, contact far stiffer than the support): it
//  pivots about the edge chord nearest the support's line of action, so the moment about the
//  tip is the normal force times the lever from the tip centre to that pivot; a compliant
//  patch would move the pivot by the patch's half-width (a few µm for aluminium at 6 lb:
//  Hertz line contact), so the rigid model is the honest one at this scale.
//  A square peg twisted by theta on a 45° chamfer: its corners ride up the chamfer, which
//  turns it back with mz against the twist; the support resists with k_ang * (commanded -
//  actual), so the peg untwists by mz / k_ang.
#include <gtest/gtest.h>

#include <cmath>

#include "io/sim/contact_model.hpp"
#include "tests/sim/contact_moves.hpp"
#include "tests/sim/sim_test_parts.hpp"

namespace rac::sim {
namespace {

using test::descend;
using test::pose;

// The geometry these closed forms are checked on: BRIEF's parts with a 4 mm chamfer fixed
// here, so the checks do not move when the cell's chamfer is calibrated.
PartsConfig parts_for(const std::string& name, double chamfer_mm = 4.0, double mu = 0.3) {
  PartsConfig p = test::shipped_parts(name);
  if (p.chamfered()) p.chamfer_width_mm = chamfer_mm;
  p.friction = mu;
  return p;
}

// The mirror image of a pose in the plane x = 0: x -> -x, and the rotations about Y and Z
// change sign (an axial vector's components in the plane flip).
Pose6 mirror_x(const Pose6& p) { return {-p.x_mm, p.y_mm, p.z_mm, p.rx_deg, -p.ry_deg, -p.rz_deg}; }
Wrench mirror_x(const Wrench& w) {
  Wrench m = w;
  m.force_lb.x() = -w.fx();
  m.moment_lbin.y() = -w.my();
  m.moment_lbin.z() = -w.mz();
  return m;
}
Wrench mirror_y(const Wrench& w) {
  Wrench m = w;
  m.force_lb.y() = -w.fy();
  m.moment_lbin.x() = -w.mx();
  m.moment_lbin.z() = -w.mz();
  return m;
}

double gap(const Wrench& a, const Wrench& b) {
  return (a.force_lb - b.force_lb).norm() + (a.moment_lbin - b.moment_lbin).norm();
}

// [W82] / BRIEF: sliding down a 45° chamfer, fx / fz = (1 - mu) / (1 + mu), toward the axis,
// from either side and along either axis.
TEST(ContactAnalytic, ChamferCrossingRatioIsOneMinusMuOverOnePlusMuFromEverySide) {
  for (const double mu : {0.1, 0.3, 0.5}) {
    ContactModel m(parts_for("circular-chamfered", 4.0, mu), {});
    const double expected = (1 - mu) / (1 + mu);
    for (const double side : {-1.0, 1.0}) {
      const auto x = descend(m, pose(0.6 * side, 0, 1.0), pose(0.6 * side, 0, -3.6), 46);
      ASSERT_EQ(x.state, ContactState::kChamfer) << mu << " " << side;
      EXPECT_NEAR(-side * x.wrench_world.fx() / x.wrench_world.fz(), expected, 0.02) << mu;
      const auto y = descend(m, pose(0, 0.6 * side, 1.0), pose(0, 0.6 * side, -3.6), 46);
      EXPECT_NEAR(-side * y.wrench_world.fy() / y.wrench_world.fz(), expected, 0.02) << mu;
      EXPECT_NEAR(gap(mirror_y(x.wrench_world), x.wrench_world), 0.0,
                  0.01 * x.wrench_world.magnitude());  // symmetric about the plane of offset
    }
  }
}

// [W82]: two-point contact begins at l2 = c d / theta; the same for a tilt either way about
// either axis (the mirrored and the quarter-turned case).
TEST(ContactAnalytic, TwoPointOnsetDepthIsCdOverThetaForEveryTiltDirection) {
  const PartsConfig parts = parts_for("circular-chamferless");
  const double d = parts.peg_size_mm;
  const double c = parts.clearance_mm / (d + parts.clearance_mm);
  for (const double tilt : {0.6, 1.0}) {
    for (const Pose6 dir : {pose(0, 0, 0, 0, 1, 0), pose(0, 0, 0, 0, -1, 0), pose(0, 0, 0, 1, 0, 0),
                            pose(0, 0, 0, -1, 0, 0)}) {
      ContactModel m(parts, {});
      const auto at = [&](double z) {
        return pose(0, 0, z, dir.rx_deg * tilt, dir.ry_deg * tilt, 0);
      };
      m.reset(at(1.0));
      double onset_l = 0.0, onset_theta = 0.0;
      for (int k = 1; k <= 200 && onset_l == 0.0; ++k) {
        const auto& r = m.move_to(at(1.0 - 0.1 * k));
        if (r.rim_contact_height_mm > 0.0) {
          onset_l = r.rim_contact_height_mm;
          onset_theta = std::hypot(r.actual.rx_deg, r.actual.ry_deg) * kRadPerDeg;
        }
      }
      ASSERT_GT(onset_l, 0.0) << tilt;
      EXPECT_NEAR(onset_l, c * d / onset_theta, 0.1 * c * d / onset_theta)
          << tilt << " rx " << dir.rx_deg << " ry " << dir.ry_deg;
    }
  }
}

// [W82] wedging: with the tilt held (an angular support 100x BRIEF's), two-point contact at
// theta0 > c/mu begins with lambda = l2 / (mu d) < 1 and wedges; at theta0 < c/mu lambda > 1
// and it never wedges (it slides or jams, and a jam is freed by the applied forces).
TEST(ContactAnalytic, WedgingNeedsThetaAboveCOverMu) {
  const PartsConfig parts = parts_for("circular-chamferless");
  const double c = parts.clearance_mm / (parts.peg_size_mm + parts.clearance_mm);
  const double critical_deg = c / parts.friction / kRadPerDeg;  // 0.69 deg (clearance 0.09)
  ASSERT_GT(2.0, critical_deg);
  ASSERT_LT(0.5, critical_deg);
  const auto worst = [&](double tilt, double side) {
    ContactModel m(parts, SupportStiffness{15.0, 3000.0});
    m.reset(pose(0, 0, 1.0, 0, side * tilt, 0));
    bool wedged = false;
    double lambda = 0.0;
    for (int k = 1; k <= 140; ++k) {
      const auto& r = m.move_to(pose(0, 0, 1.0 - 0.1 * k, 0, side * tilt, 0));
      wedged = wedged || r.state == ContactState::kWedged;
      if (r.rim_contact_height_mm > 0.0 && lambda == 0.0)
        lambda = r.rim_contact_height_mm / (parts.friction * parts.peg_size_mm);
    }
    return std::make_pair(wedged, lambda);
  };
  for (const double side : {1.0, -1.0}) {
    const auto [wedged_steep, lambda_steep] = worst(2.0, side);
    EXPECT_TRUE(wedged_steep) << side;
    EXPECT_LT(lambda_steep, 1.0) << side;
    const auto [wedged_shallow, lambda_shallow] = worst(0.5, side);
    EXPECT_FALSE(wedged_shallow) << side;
    EXPECT_GT(lambda_shallow, 1.0) << side;
  }
}

// Jamming and sliding mirrored: the same push sequence mirrored in x gives the same states and
// the mirrored wrenches, step by step (the parallelogram itself is checked, one side, in
// test_contact_model.cpp).
TEST(ContactAnalytic, TwoPointSlidingAndJammingAreMirrorSymmetric) {
  const PartsConfig parts = parts_for("circular-chamferless");
  ContactModel a(parts, {}), b(parts, {});
  const Pose6 start = pose(0, 0, 1.0, 0, 1.0, 0);
  a.reset(start);
  b.reset(mirror_x(start));
  int jammed = 0, two_point = 0;
  const auto step = [&](const Pose6& p) {
    const auto& ra = a.move_to(p);
    const auto& rb = b.move_to(mirror_x(p));
    EXPECT_EQ(ra.state, rb.state) << p.z_mm;
    EXPECT_NEAR(gap(mirror_x(ra.wrench_world), rb.wrench_world), 0.0,
                0.01 * ra.wrench_world.magnitude() + 1e-3)
        << p.z_mm;
    jammed += ra.state == ContactState::kJammed;
    two_point += ra.state == ContactState::kTwoPoint;
  };
  for (int k = 1; k <= 100; ++k) step(pose(0, 0, 1.0 - 0.1 * k, 0, 1.0, 0));
  step(pose(-0.3, 0, -9.0, 0, 1.0, 0));
  for (int k = 0; k <= 20; ++k) step(pose(-0.3, 0, -9.05 - 0.05 * k, 0, 1.0, 0));
  EXPECT_GT(two_point, 5);
  EXPECT_GE(jammed, 1);
}

// The peg resting on a chamferless hole's rim, offset e: rigid contact (the model's penalty
// is > 100x the support's stiffness, as aluminium on aluminium is), so the peg's flat bottom
// settles on the rim and the face until the load's resultant passes under the support: the
// peg tips into the hole by a hair and the moment about the tip is the support's reaction to
// that tilt, M = k_ang * theta (the support law), far below a flat bearing's lever times fz.
// A compliant patch would only move the pivot by the patch's half-width (µm, Hertz contact at
// 6 lb), so the rigid answer is the honest one. Against the thesis (Fig. 9.14: rim patterns
// at about +-1.5 lb·in for fz ~ 6 lb) it is an order of magnitude low: the printout says by
// how much (io/sim/README.md, "Calibration").
TEST(ContactAnalytic, RimMomentIsTheSupportsReactionToThePegsTilt) {
  const PartsConfig parts = parts_for("circular-chamferless");
  const double k_ang = 30.0;
  for (const double e : {1.1, 3.0}) {
    const auto rest = [&](double x) {
      ContactModel m(parts, SupportStiffness{15.0, k_ang});
      m.reset(pose(x, 0, 1.0));
      double z = 1.0;
      while (m.result().wrench.fz() < 6.0 && z > -3.0) m.move_to(pose(x, 0, z -= 0.02));
      return m.result();
    };
    const ContactResult res = rest(-e);
    ASSERT_EQ(res.state, ContactState::kRim) << e;
    const double my = res.wrench_world.my();
    EXPECT_GT(my, 0.0) << e;                 // the rim on the -X side pushes the -X side up ...
    EXPECT_GT(res.actual.ry_deg, 0.0) << e;  // ... as the peg tips into the hole (+X down)
    EXPECT_NEAR(my, k_ang * res.actual.ry_deg, 0.03 * my) << e;
    const double flat_lever_mm = 0.5 * parts.peg_size_mm - e;  // bearing on the near rim
    EXPECT_LT(std::abs(my) * kMmPerInch, 0.2 * flat_lever_mm * res.wrench_world.fz()) << e;
    const ContactResult mirrored = rest(e);
    EXPECT_NEAR(mirrored.wrench_world.my(), -my, 0.03 * std::abs(my)) << e;
    std::printf("rim e=%.1f mm: fz %.2f lb  my %.3f lb·in (thesis Fig. 9.14: ~1.5 at 6 lb)\n", e,
                res.wrench_world.fz(), my);
  }
}

// A square peg twisted on the chamfer: the chamfer turns it back against the twist, and by as
// much as the twist stiffness lets the moment turn it: (commanded - actual) rz = mz / k_ang.
TEST(ContactAnalytic, TheChamferUntwistsASquarePegByMzOverTheTwistStiffness) {
  for (const double k_ang : {3.0, 30.0}) {
    ContactModel m(parts_for("square-chamfered"), SupportStiffness{15.0, k_ang});
    for (const double twist : {3.0, -3.0}) {
      const auto r = descend(m, pose(0, 0, 1.0, 0, 0, twist), pose(0, 0, -3.6, 0, 0, twist), 46);
      ASSERT_EQ(r.state, ContactState::kChamfer) << k_ang;
      EXPECT_LT(r.wrench.mz() * twist, 0.0) << k_ang;  // against the twist
      const double untwist_deg = twist - r.actual.rz_deg;
      EXPECT_NEAR(untwist_deg, -r.wrench.mz() / k_ang, 0.02 * std::abs(untwist_deg) + 1e-3)
          << k_ang << " " << twist;
      std::printf("twist %.0f deg, k %.0f lb·in/deg: mz %.3f lb·in, untwisted %.3f deg\n", twist,
                  k_ang, r.wrench.mz(), untwist_deg);
    }
  }
}

// The support law with the compliance centre h up the peg's axis (a = R (0,0,h)): at
// equilibrium the peg's tilt balances the contact's moment about the tip less the moment of
// the linear spring's pull at the centre: k_ang theta = M_c - a x F_c (world axes, small
// angles). With h = 0 the tilt is M_c / k_ang; with h > 0 the chamfer's push toward the axis
// also leans the peg: one edge on the chamfer, from either side.
TEST(ContactAnalytic, ThePegTiltsByTheMomentAboutTheComplianceCentre) {
  const double k_ang_lbmm_per_rad = 30.0 * kMmPerInch / kRadPerDeg;
  for (const double h : {0.0, 100.0}) {
    for (const double side : {1.0, -1.0}) {
      ContactModel m(parts_for("circular-chamfered"), SupportStiffness{15.0, 30.0, h});
      const auto r = descend(m, pose(0.6 * side, 0, 1.0), pose(0.6 * side, 0, -3.6), 46);
      ASSERT_EQ(r.state, ContactState::kChamfer) << h;
      const Eigen::Vector3d f = r.wrench_world.force_lb;
      const Eigen::Vector3d mc = r.wrench_world.moment_lbin * kMmPerInch;
      const Eigen::Vector3d theta = (mc - Eigen::Vector3d(0, 0, h).cross(f)) / k_ang_lbmm_per_rad;
      EXPECT_NEAR(r.actual.ry_deg, theta.y() / kRadPerDeg,
                  0.03 * std::abs(theta.y() / kRadPerDeg) + 1e-3)
          << h << " " << side;
      EXPECT_NEAR(r.actual.rx_deg, 0.0, 1e-3) << h;
    }
  }
}

// The wrist bends (about its X/Y) and twists (about its Z) on separate springs: the chamfer's
// tilt follows the bending stiffness alone, a square peg's untwist the twist stiffness alone,
// whatever the other is (k_rot = R diag(k_bend, k_bend, k_twist) R^T in the wrist's frame).
TEST(ContactAnalytic, BendingAndTwistAreSeparateSprings) {
  const double h = 100.0;
  for (const double k_bend : {30.0, 90.0}) {
    ContactModel m(parts_for("circular-chamfered"), SupportStiffness{15.0, 30.0, h, k_bend});
    const auto r = descend(m, pose(0.6, 0, 1.0), pose(0.6, 0, -3.6), 46);
    ASSERT_EQ(r.state, ContactState::kChamfer) << k_bend;
    const Eigen::Vector3d f = r.wrench_world.force_lb;
    const Eigen::Vector3d mc = r.wrench_world.moment_lbin * kMmPerInch;
    const double theta_deg = (mc - Eigen::Vector3d(0, 0, h).cross(f)).y() /
                             (k_bend * kMmPerInch / kRadPerDeg) / kRadPerDeg;
    EXPECT_NEAR(r.actual.ry_deg, theta_deg, 0.03 * std::abs(theta_deg) + 1e-3) << k_bend;
  }
  for (const double k_bend : {45.0, 300.0}) {
    const double k_twist = 30.0;
    ContactModel m(parts_for("square-chamfered"), SupportStiffness{15.0, k_twist, 0.0, k_bend});
    const auto r = descend(m, pose(0, 0, 1.0, 0, 0, 3.0), pose(0, 0, -3.6, 0, 0, 3.0), 46);
    ASSERT_EQ(r.state, ContactState::kChamfer) << k_bend;
    const double untwist_deg = 3.0 - r.actual.rz_deg;
    EXPECT_NEAR(untwist_deg, -r.wrench.mz() / k_twist, 0.02 * std::abs(untwist_deg) + 1e-3)
        << k_bend;
  }
}

// A square peg offset along the diagonal lands its bottom edges on both faces of the mitred
// chamfer at once, its corner in the crease between them. The configuration is symmetric about
// the diagonal, so the wrench must be too (fx = fy, mz = 0), and pressing further loads it
// smoothly. Taking the nearer face alone flipped the corner's normal between the faces across
// the diagonal: Newton cycled between the mirror states, no substep converged, and fz jumped
// between 3 and 64 lb from one 0.1 mm to the next (issue #13's square-peg force limits).
TEST(ContactAnalytic, ASquarePegInTheChamfersCreaseLoadsSymmetricallyAndSmoothly) {
  for (const double h : {0.0, 150.0}) {
    for (const auto& [sx, sy] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}}) {
      ContactModel m(parts_for("square-chamfered"), SupportStiffness{15.0, 30.0, h});
      m.reset(pose(2.5 * sx, 2.5 * sy, 1.0));
      double last_fz = 0.0;
      for (int k = 0; k <= 14; ++k) {
        const double z = -1.6 - 0.1 * k;
        const ContactResult& r = m.move_to(pose(2.5 * sx, 2.5 * sy, z));
        const auto where = ::testing::Message()
                           << "h " << h << " quadrant " << sx << "," << sy << " z " << z;
        ASSERT_TRUE(r.converged) << where;
        ASSERT_EQ(r.state, ContactState::kChamfer) << where;
        EXPECT_NEAR(r.wrench_world.fx() * sx, r.wrench_world.fy() * sy,
                    1e-3 * std::abs(r.wrench_world.fx()) + 1e-4)
            << where;
        EXPECT_LT(r.wrench_world.fx() * sx, 0.0) << where;  // pushed back toward the axis
        EXPECT_NEAR(r.wrench_world.mz(), 0.0, 1e-3) << where;
        EXPECT_GT(r.wrench.fz(), last_fz) << where;        // loads as it is pressed
        EXPECT_LT(r.wrench.fz() - last_fz, 2.0) << where;  // a 0.1 mm press: no jump
        last_fz = r.wrench.fz();
      }
    }
  }
}

// Contact labels follow the load: the peg on the hole's bottom is "bottom" (its load spread
// over every outline sample), the radiused-square on its chamfer is "chamfer".
TEST(ContactAnalytic, LabelsFollowTheLoad) {
  ContactModel m(parts_for("circular-chamfered"), {});
  const auto bottom = descend(m, pose(0, 0, 1.0), pose(0, 0, -20.4), 200);
  EXPECT_EQ(bottom.state, ContactState::kBottom);
  EXPECT_GT(bottom.wrench.fz(), 4.0);
  ContactModel rs(parts_for("radiused-square-chamfered"), {});
  const auto chamfer = descend(rs, pose(-0.6, -0.6, 1.0), pose(-0.6, -0.6, -3.7), 47);
  EXPECT_EQ(chamfer.state, ContactState::kChamfer);
  const auto face = descend(rs, pose(40, 30, 1.0), pose(40, 30, -0.3), 13);
  EXPECT_EQ(face.state, ContactState::kFace);
}

}  // namespace
}  // namespace rac::sim
