// The contact model against the physics the issue and BRIEF demand: free space, the face and
// its lever arms, the chamfer (slide with mu < 1, stick with mu > 1), symmetry of the three
// sections, Whitney's two-point depth and jamming parallelogram, and real-time safety.
#include <gtest/gtest.h>

#include <cmath>

#include "io/sim/contact_model.hpp"
#include "tests/sim/contact_moves.hpp"
#include "tests/sim/sim_test_parts.hpp"
#include "tests/support/alloc_counter.hpp"

namespace rac::sim {
namespace {

using test::descend;
using test::pose;

// BRIEF's geometry (a 4 mm chamfer, mu 0.3), which these cases are written for, whatever the
// shipped files are calibrated to.
PartsConfig shipped_parts(const std::string& name) {
  PartsConfig p = test::shipped_parts(name);
  if (p.chamfered()) p.chamfer_width_mm = 4.0;
  p.friction = 0.3;
  return p;
}

TEST(ContactModel, FreeSpaceGivesZeroWrenchAndTheCommandedPose) {
  ContactModel m(shipped_parts("circular-chamfered"), {});
  const auto& r = m.probe_static(pose(3.0, -2.0, 4.0, 1.0, -2.0, 5.0));
  EXPECT_EQ(r.state, ContactState::kFree);
  EXPECT_EQ(r.wrench.magnitude(), 0.0);
  EXPECT_NEAR(r.actual.x_mm, 3.0, 1e-9);
  EXPECT_NEAR(r.actual.ry_deg, -2.0, 1e-9);
  EXPECT_NEAR(r.actual.rz_deg, 5.0, 1e-9);
}

TEST(ContactModel, PressingOnTheFaceGrowsFzByTheSupportStiffness) {
  const SupportStiffness support{15.0, 30.0};
  ContactModel m(shipped_parts("square-chamfered"), support);
  for (const double press : {0.1, 0.4, 1.0}) {
    const auto& r = m.probe_static(pose(30.0, 25.0, -press));
    EXPECT_EQ(r.state, ContactState::kFace);
    EXPECT_NEAR(r.wrench.fz(), support.linear_lb_per_mm * press, 0.01 * 15.0 * press);
    EXPECT_NEAR(r.wrench.fx(), 0.0, 1e-3);
    EXPECT_NEAR(r.wrench.mx(), 0.0, 1e-2);  // flat: the pressure centre is under the tip
    EXPECT_NEAR(r.wrench.my(), 0.0, 1e-2);
  }
}

TEST(ContactModel, ATiltedPegOnTheFaceFeelsTheMomentOfItsLowestEdge) {
  ContactModel m(shipped_parts("circular-chamfered"), {});
  // Axis leaning +X (ry > 0): the +X edge of the tip is lowest and touches first, 12.5 mm
  // from the tip centre, so My = -12.5 mm * Fz and the moment untilts the peg.
  const auto& r = m.probe_static(pose(30.0, 0.0, -0.5, 0.0, 3.0, 0.0));
  EXPECT_EQ(r.state, ContactState::kFace);
  EXPECT_GT(r.wrench_world.fz(), 1.0);
  EXPECT_NEAR(r.wrench_world.my(), -12.5 / kMmPerInch * r.wrench_world.fz(),
              0.01 * std::abs(r.wrench_world.my()));
  EXPECT_LT(r.actual.ry_deg, 3.0);
  // Tilting about X instead (rx > 0 lowers the -Y edge): Mx = r_y * Fz = -12.5 mm * Fz.
  const auto& s = m.probe_static(pose(30.0, 0.0, -0.5, 3.0, 0.0, 0.0));
  EXPECT_NEAR(s.wrench_world.mx(), -12.5 / kMmPerInch * s.wrench_world.fz(),
              0.01 * std::abs(s.wrench_world.mx()));
}

TEST(ContactModel, TheChamferPushesTheOffsetPegTowardTheHoleAndItSlidesIn) {
  ContactModel m(shipped_parts("circular-chamfered"), {});
  // Offset -0.6 mm: the -X edge lands on the 45° chamfer.
  const auto& on_chamfer = descend(m, pose(-0.6, 0, 1.0), pose(-0.6, 0, -3.6), 46);
  ASSERT_EQ(on_chamfer.state, ContactState::kChamfer);
  EXPECT_GT(on_chamfer.wrench.fx(), 0.0);  // pushed toward +X, the hole's centre
  EXPECT_GT(on_chamfer.wrench.fz(), 0.0);
  // Sliding on a 45° slope with friction: fx/fz = (1 - mu)/(1 + mu).
  EXPECT_NEAR(on_chamfer.wrench_world.fx() / on_chamfer.wrench_world.fz(), 0.7 / 1.3, 0.02);
  EXPECT_GT(on_chamfer.actual.x_mm, -0.6);
  // Keep pushing down: the deflection carries the peg past the chamfer into the hole.
  const auto& in = descend(m, pose(-0.6, 0, 1.0), pose(-0.6, 0, -9.0), 100);
  EXPECT_GT(in.depth_mm, 5.0);
  EXPECT_GT(in.actual.x_mm, -0.06);  // within the clearance of the centre
}

TEST(ContactModel, TheChamferHoldsThePegWhenFrictionExceedsTan45) {
  PartsConfig parts = shipped_parts("circular-chamfered");
  parts.friction = 1.2;
  ContactModel m(parts, {});
  const auto& r = descend(m, pose(-0.6, 0, 1.0), pose(-0.6, 0, -9.0), 100);
  EXPECT_EQ(r.state, ContactState::kChamfer);
  EXPECT_NEAR(r.actual.x_mm, -0.6, 0.01);  // stuck where it touched
  EXPECT_LT(r.depth_mm, 4.0);
  EXPECT_GT(r.wrench.fz(), 50.0);  // all the push goes into the surface
}

TEST(ContactModel, CircularPatternsRotateWithTheOffset) {
  ContactModel m(shipped_parts("circular-chamfered"), {});
  const auto base = m.probe_static(pose(-1.0, 0.0, -3.5)).wrench_world;
  ASSERT_GT(base.fx(), 0.5);
  for (const double deg : {90.0, 210.0}) {
    const double a = deg * kRadPerDeg;
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto w = m.probe_static(pose(-std::cos(a), -std::sin(a), -3.5)).wrench_world;
    const Eigen::Vector3d f = rot * base.force_lb;
    const Eigen::Vector3d mo = rot * base.moment_lbin;
    EXPECT_NEAR((w.force_lb - f).norm(), 0.0, 0.03 * base.force_lb.norm()) << deg;
    EXPECT_NEAR((w.moment_lbin - mo).norm(), 0.0, 0.03 * base.moment_lbin.norm()) << deg;
  }
}

TEST(ContactModel, SquarePatternsHaveQuarterTurnSymmetry) {
  ContactModel m(shipped_parts("square-chamfered"), {});
  const auto base = m.probe_static(pose(-1.0, -0.4, -3.8, 0, 0, 1.0)).wrench_world;
  ASSERT_GT(base.magnitude(), 0.5);
  const auto turned = m.probe_static(pose(0.4, -1.0, -3.8, 0, 0, 1.0)).wrench_world;
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR((turned.force_lb - rot * base.force_lb).norm(), 0.0, 0.01 * base.magnitude());
  EXPECT_NEAR((turned.moment_lbin - rot * base.moment_lbin).norm(), 0.0, 0.01 * base.magnitude());
}

TEST(ContactModel, ATwistedSquarePegTouchesWithItsCornersAndFeelsAnRzMoment) {
  ContactModel m(shipped_parts("square-chamfered"), {});
  const ContactResult r = m.probe_static(pose(0, 0, -3.6, 0, 0, 3.0));
  EXPECT_EQ(r.state, ContactState::kChamfer);
  EXPECT_LT(r.wrench.mz(), -0.05);  // the chamfer turns the corners back toward rz = 0
  EXPECT_NEAR(r.wrench.fx(), 0.0, 0.05 * r.wrench.fz());  // four corners balance laterally
  const ContactResult mirror = m.probe_static(pose(0, 0, -3.6, 0, 0, -3.0));
  EXPECT_NEAR(mirror.wrench.mz(), -r.wrench.mz(), 0.02 * std::abs(r.wrench.mz()));
}

TEST(ContactModel, TheRadiusedSquareIsAsymmetric) {
  // Mirror offsets about the YZ plane: the square's patterns mirror exactly, the
  // radiused-square's do not (its rounded corner is on the +X+Y side only).
  const auto mirror_gap = [](const std::string& parts) {
    ContactModel m(shipped_parts(parts), {});
    const auto a = m.probe_static(pose(-1.2, -1.2, -3.8)).wrench_world;
    const auto b = m.probe_static(pose(1.2, 1.2, -3.8)).wrench_world;
    // The point mirror maps fx, fy -> -fx, -fy, fz -> fz, mx, my -> -mx, -my.
    const Eigen::Vector3d fa(-a.fx(), -a.fy(), a.fz());
    const Eigen::Vector3d ma(-a.mx(), -a.my(), a.mz());
    return ((b.force_lb - fa).norm() + (b.moment_lbin - ma).norm()) / a.magnitude();
  };
  EXPECT_LT(mirror_gap("square-chamfered"), 0.01);
  EXPECT_GT(mirror_gap("radiused-square-chamfered"), 0.2);
}

TEST(ContactModel, ChamferlessRimTiltsThePegIntoTheHole) {
  ContactModel m(shipped_parts("circular-chamferless"), {});
  // Offset -0.5 mm: the tip centre is outside the rim arc's support, so the peg tips in
  // (ry > 0: +X side down) and the rim pushes My > 0 against the tilt.
  const auto& r = m.probe_static(pose(-0.5, 0, -0.5));
  EXPECT_EQ(r.state, ContactState::kRim);
  EXPECT_GT(r.wrench.my(), 0.1);
  EXPECT_GT(r.actual.ry_deg, 0.0);
  EXPECT_NEAR(r.wrench.fz(), 7.5, 0.1);
}

// Whitney: l2 = c*d/theta, c = (D - d)/D, for the actual tilt theta at the onset.
TEST(ContactModel, TwoPointContactBeginsAtWhitneysDepth) {
  const PartsConfig parts = shipped_parts("circular-chamferless");
  const double d = parts.peg_size_mm;
  const double c = parts.clearance_mm / (d + parts.clearance_mm);
  for (const double tilt : {0.5, 0.8, 1.2}) {
    ContactModel m(parts, {});
    m.reset(pose(0, 0, 1.0, 0, tilt, 0));
    double onset_l = 0.0, onset_theta = 0.0;
    for (int k = 1; k <= 200 && onset_l == 0.0; ++k) {
      const auto& r = m.move_to(pose(0, 0, 1.0 - 0.1 * k, 0, tilt, 0));
      if (r.rim_contact_height_mm > 0.0) {
        onset_l = r.rim_contact_height_mm;
        onset_theta = r.actual.ry_deg * kRadPerDeg;
      }
    }
    ASSERT_GT(onset_l, 0.0) << tilt;
    EXPECT_NEAR(onset_l, c * d / onset_theta, 0.1 * c * d / onset_theta) << tilt;
  }
}

// Whitney's jamming parallelogram, in this model's convention: contact wrench on the peg,
// world axes, about the tip; the peg axis leans +X (tilt theta), so its bottom edge A touches
// the -X wall and the +X rim B touches its side at l along the axis. Sliding down in two-point
// contact, both frictions are saturated (mu f along the wall at A, along the peg at B), so the
// ratios (Fx/Fz, My/Fz) lie on the line through the two contacts' sliding wrenches; ratios
// beyond it (away from the origin, a pure push) are inside the friction cone: jammed. To first
// order in theta the line is Whitney's -My/(r Fz) + mu (1 + lambda) Fx/Fz = lambda with
// lambda = l/(2 r mu); the exact line is used here because its theta/mu terms reach ~4%.
// Returns the signed distance past the line, scaled so that the origin is at -1.
double parallelogram_excess(const ContactResult& r, double mu) {
  const double rr = 12.5;
  const double th = r.actual.ry_deg * kRadPerDeg;
  const double l = r.rim_contact_height_mm;
  const Eigen::Vector2d pa(-rr * std::cos(th), rr * std::sin(th));  // (x, z) from the tip
  const Eigen::Vector2d fa(1.0, mu);
  const Eigen::Vector2d pb(rr * std::cos(th) + l * std::sin(th),
                           -rr * std::sin(th) + l * std::cos(th));
  const Eigen::Vector2d fb(-std::cos(th) + mu * std::sin(th), std::sin(th) + mu * std::cos(th));
  const auto ratio = [](const Eigen::Vector2d& p, const Eigen::Vector2d& f) {
    return Eigen::Vector2d(f.x() / f.y(), (p.y() * f.x() - p.x() * f.y()) / f.y());
  };
  const Eigen::Vector2d a = ratio(pa, fa), b = ratio(pb, fb);
  const auto& w = r.wrench_world;
  const Eigen::Vector2d p(w.fx() / w.fz(), w.my() * kMmPerInch / w.fz());
  const auto side = [&](const Eigen::Vector2d& q) {
    const Eigen::Vector2d u = b - a, v = q - a;
    return u.x() * v.y() - u.y() * v.x();
  };
  return -side(p) / side(Eigen::Vector2d::Zero());
}

TEST(ContactModel, InsideTheJammingParallelogramThePegSlidesOutsideItJams) {
  const PartsConfig parts = shipped_parts("circular-chamferless");
  ContactModel m(parts, {});
  m.reset(pose(0, 0, 1.0, 0, 1.0, 0));
  int sliding = 0, jammed = 0;
  const auto check = [&](const ContactResult& r) {
    if (r.state == ContactState::kTwoPoint && r.rim_contact_height_mm > 0.0) {
      EXPECT_NEAR(parallelogram_excess(r, parts.friction), 0.0, 0.01);  // both slip: on it
      ++sliding;
    }
    if (r.state == ContactState::kJammed) {
      EXPECT_GT(parallelogram_excess(r, parts.friction), 0.01);
      ++jammed;
    }
  };
  for (int k = 1; k <= 100; ++k) check(m.move_to(pose(0, 0, 1.0 - 0.1 * k, 0, 1.0, 0)));
  // Press the tip toward the wall it touches: friction at that wall grows, the ratio leaves
  // the parallelogram and the next push down jams; more push brings it back and it slides.
  m.move_to(pose(-0.3, 0, -9.0, 0, 1.0, 0));
  const double depth_before = m.result().depth_mm;
  const auto& first = m.move_to(pose(-0.3, 0, -9.05, 0, 1.0, 0));
  EXPECT_EQ(first.state, ContactState::kJammed);
  EXPECT_NEAR(first.depth_mm, depth_before, 1e-3);
  check(first);
  for (int k = 1; k <= 20; ++k) check(m.move_to(pose(-0.3, 0, -9.05 - 0.05 * k, 0, 1.0, 0)));
  EXPECT_GT(sliding, 10);
  EXPECT_GE(jammed, 1);
  EXPECT_GT(m.result().depth_mm, depth_before + 0.2);
}

TEST(ContactModel, AShallowTwoPointContactWithAStiffTiltWedges) {
  // Tilt 2 deg: two-point contact begins at l2 = 0.09 mm / 0.035 = 2.6 mm, less than mu*d =
  // 7.5 mm (lambda < 1); an angular support 100x stiffer than BRIEF's will not let the peg
  // untilt, so pushing on only deforms the contacts.
  ContactModel m(shipped_parts("circular-chamferless"), SupportStiffness{15.0, 3000.0});
  m.reset(pose(0, 0, 1.0, 0, 2.0, 0));
  double depth = 0.0;
  for (int k = 1; k <= 80; ++k) {
    const auto& r = m.move_to(pose(0, 0, 1.0 - 0.1 * k, 0, 2.0, 0));
    if (r.state == ContactState::kWedged) {
      EXPECT_LT(r.rim_contact_height_mm, 0.3 * 25.0);
      // A 0.1 mm push gains only the contacts' elastic creep (penalty model), no sliding.
      EXPECT_LT(r.depth_mm - depth, 0.015);
    }
    depth = r.depth_mm;
  }
  EXPECT_EQ(m.result().state, ContactState::kWedged);
  EXPECT_LT(m.result().depth_mm, 3.0);
  EXPECT_GT(m.result().wrench.fz(), 30.0);  // the push goes into the walls
}

TEST(ContactModel, FrictionHistoryPersistsBetweenMovesAndResetForgetsIt) {
  ContactModel m(shipped_parts("circular-chamfered"), {});
  const auto a = descend(m, pose(30, 0, 1.0), pose(30, 0, -0.5), 10).wrench;
  // Drag sideways while pressed: friction opposes the drag (environment on the peg: -X).
  const auto dragged = m.move_to(pose(30.5, 0, -0.5)).wrench;
  EXPECT_LT(dragged.fx(), -0.5);
  EXPECT_NEAR(dragged.fx(), -0.3 * dragged.fz(), 0.01 * dragged.fz());  // sliding: mu*fz
  // The same pose reached straight from above carries no lateral force.
  const auto fresh = m.probe_static(pose(30.5, 0, -0.5)).wrench;
  EXPECT_NEAR(fresh.fx(), 0.0, 1e-3);
  EXPECT_NEAR(a.fz(), fresh.fz(), 1e-3);
}

TEST(ContactModel, MovesAllocateNothing) {
  ContactModel m(shipped_parts("radiused-square-chamfered"), {});
  m.reset(pose(-1.0, 0.5, 1.0, 0, 0, 2.0));
  rac::test::AllocationScope scope;
  for (int k = 1; k <= 40; ++k) m.move_to(pose(-1.0, 0.5, 1.0 - 0.2 * k, 0, 0, 2.0));
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_NE(m.result().state, ContactState::kFree);
}

TEST(ContactModel, NonFiniteCommandsAreRefusedWithoutMoving) {
  ContactModel m(shipped_parts("circular-chamfered"), {});
  m.reset(pose(0, 0, 2.0));
  const auto& r = m.move_to(pose(0, 0, std::nan("")));
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(m.commanded().z_mm, 2.0);
}

}  // namespace
}  // namespace rac::sim
