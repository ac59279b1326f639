#include "io/sim/contact_model.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace rac::sim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

std::string_view to_string(ContactState state) noexcept {
  switch (state) {
    case ContactState::kFree:
      return "free";
    case ContactState::kFace:
      return "face";
    case ContactState::kChamfer:
      return "chamfer";
    case ContactState::kRim:
      return "rim";
    case ContactState::kOnePoint:
      return "one-point";
    case ContactState::kTwoPoint:
      return "two-point";
    case ContactState::kJammed:
      return "jammed";
    case ContactState::kWedged:
      return "wedged";
    case ContactState::kInserted:
      return "inserted";
    case ContactState::kBottom:
      return "bottom";
  }
  return "?";
}

struct ContactModel::Evaluation {
  Vec6 wrench = Vec6::Zero();     // contact wrench on the peg about its tip: lb, lb·mm
  Mat6 stiffness = Mat6::Zero();  // d(-wrench)/d(pose), pose = (dp [mm], dtheta [rad])
  int contacts = 0;
  bool commit = false;  // update the friction anchors (the substep's final evaluation)
};

namespace {

Mat3 cross_matrix(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

struct Penetration {
  double depth = std::numeric_limits<double>::infinity();
  Vec3 normal = Vec3::UnitZ();
  // In a crease, the second constrained direction (unit, normal to `normal`): motion along it
  // presses into one face as it leaves the other, so it is held like the normal, not by
  // friction. Zero on a single face.
  Vec3 normal2 = Vec3::Zero();
  Feature feature = Feature::kFace;
  void offer(double d, const Vec3& n, Feature f, const Vec3& n2 = Vec3::Zero()) {
    if (d < depth) {
      depth = d;
      normal = n;
      normal2 = n2;
      feature = f;
    }
  }
};

// A contact on the peg's side inside the hole: the peg's bottom edge on the wall below the
// rim, or the rim on the peg's side above its bottom edge. A hole edge crossing the peg's bottom
// corner is not one (that is the peg resting on the rim): kSideMargin keeps those apart.
constexpr double kSideMarginMm = 0.1;
bool is_side_contact(const ContactSample& s, double chamfer_mm) {
  if (s.feature == Feature::kWall) return s.point.z() < -chamfer_mm - kSideMarginMm;
  return s.feature == Feature::kRimOnSide && s.height_on_peg > kSideMarginMm;
}

// A point past both faces of a crease (two planes meeting at a mitred corner of a square
// hole: its two chamfer faces, or its two walls) must leave both, so its penetration is its
// distance to the crease line, not to the nearer face: with d_i its depth below face i (unit
// normal n_i), the way out is v = a n1 + b n2 with v.n1 = d1, v.n2 = d2. When b <= 0 the
// nearest way out is through face 1 alone. The nearer face alone would flip the normal from
// one face to the other as the point crosses the corner's diagonal, and the solver then
// cycles between the two mirror states (a square peg's corner on the diagonal, issue #13).
void offer_crease(double d1, const Vec3& n1, double d2, const Vec3& n2, Feature feature,
                  Penetration& out) {
  const double c = n1.dot(n2);
  const double a = (d1 - c * d2) / (1.0 - c * c);
  const double b = (d2 - c * d1) / (1.0 - c * c);
  if (b <= 0.0 || a <= 0.0) {
    out.offer(d1, n1, feature);
    return;
  }
  const Vec3 v = a * n1 + b * n2;
  const double depth = v.norm();
  const Vec3 normal = v / depth;
  const Vec3 across = n1 - n1.dot(normal) * normal;  // in the faces' span, normal to v
  out.offer(depth, normal, feature, across.normalized());
}

Pose6 lerp(const Pose6& a, const Pose6& b, double t) {
  Pose6 p;
  p.x_mm = a.x_mm + t * (b.x_mm - a.x_mm);
  p.y_mm = a.y_mm + t * (b.y_mm - a.y_mm);
  p.z_mm = a.z_mm + t * (b.z_mm - a.z_mm);
  p.rx_deg = a.rx_deg + t * (b.rx_deg - a.rx_deg);
  p.ry_deg = a.ry_deg + t * (b.ry_deg - a.ry_deg);
  p.rz_deg = a.rz_deg + t * (b.rz_deg - a.rz_deg);
  return p;
}

int steps_for(const Pose6& a, const Pose6& b, double step_mm, double step_deg) {
  const double lin = (b.position() - a.position()).norm();
  const double ang = (b.angles_deg() - a.angles_deg()).cwiseAbs().maxCoeff();
  return std::max(1, static_cast<int>(std::ceil(std::max(lin / step_mm, ang / step_deg))));
}

bool finite(const Pose6& p) {
  return std::isfinite(p.x_mm) && std::isfinite(p.y_mm) && std::isfinite(p.z_mm) &&
         std::isfinite(p.rx_deg) && std::isfinite(p.ry_deg) && std::isfinite(p.rz_deg);
}

}  // namespace

ContactModel::ContactModel(const PartsConfig& parts, const SupportStiffness& support,
                           const ContactNumerics& numerics)
    : parts_(parts),
      peg_(parts.peg_section()),
      hole_(parts.hole_section()),
      numerics_(numerics),
      k_lin_(support.linear_lb_per_mm),
      k_ang_(support.angular_lbin_per_deg * kMmPerInch / kRadPerDeg),
      k_bend_((support.bending_lbin_per_deg > 0.0 ? support.bending_lbin_per_deg
                                                  : support.angular_lbin_per_deg) *
              kMmPerInch / kRadPerDeg),
      centre_mm_(support.compliance_centre_mm),
      mu_(parts.friction) {
  std::vector<Eigen::Vector2d> outline;
  peg_.outline(numerics.outline_points, 0.0, outline);
  for (const auto& q : outline) peg_points_.emplace_back(q.x(), q.y(), 0.0);

  const double c = parts.chamfer_width_mm;
  outline.clear();
  hole_.outline(numerics.rim_points, 0.0, outline);
  for (const auto& q : outline) {
    rim_points_.emplace_back(q.x(), q.y(), -c);
    rim_is_wall_top_.push_back(true);
  }
  if (parts.chamfered()) {
    outline.clear();
    hole_.outline(numerics.rim_points, c, outline);
    for (const auto& q : outline) {
      rim_points_.emplace_back(q.x(), q.y(), 0.0);
      rim_is_wall_top_.push_back(false);
    }
  }
  peg_anchors_.resize(peg_points_.size());
  rim_anchors_.resize(rim_points_.size());
  samples_.reserve(peg_points_.size() + rim_points_.size());
  reset(Pose6{0.0, 0.0, 20.0, 0.0, 0.0, 0.0});
}

void ContactModel::reset(const Pose6& commanded) noexcept {
  commanded_ = commanded;
  p_ = commanded.position();
  r_ = rotation_of(commanded);
  for (auto& a : peg_anchors_) a.active = false;
  for (auto& a : rim_anchors_) a.active = false;
  samples_.clear();
  moved_ = false;
  pushed_in_ = false;
  advance_ = 1.0;
  classify();
}

// The block solid: z < 0 within the block, minus the hole's cavity (chamfer ring above
// z = -c, the hole section below, down to the bottom). The nearest of the candidate surfaces
// gives the penetration depth and the normal pushing the point out.
static bool block_penetration(const Vec3& pt, const Section& hole, const PartsConfig& parts,
                              Penetration& out) {
  const double z = pt.z();
  if (z >= 0.0) return false;
  const double half = 0.5 * parts.block_size_mm;
  if (std::abs(pt.x()) > half || std::abs(pt.y()) > half) return false;
  const double c = parts.chamfer_width_mm;
  const double depth = parts.hole_depth_mm;
  const SectionDistance sd = hole.distance(pt.head<2>());
  const double f = sd.distance_mm;
  if (z >= -depth && f < (z > -c ? c + z : 0.0)) return false;  // in the cavity

  const Vec3 inward(-sd.outward.x(), -sd.outward.y(), 0.0);  // toward the hole's axis
  // The other face of a mitred corner, when the point is past it too (a crease).
  const std::optional<SectionDistance> partner = hole.mitre_partner(pt.head<2>());
  const double f2 = partner ? partner->distance_mm : -std::numeric_limits<double>::infinity();
  const Vec3 inward2 = partner ? Vec3(-partner->outward.x(), -partner->outward.y(), 0.0) : inward;
  if (f >= c) out.offer(-z, Vec3::UnitZ(), Feature::kFace);
  if (c > 0.0 && z > -c - 1e-9) {
    const double e = f - (c + z);  // horizontal excess past the chamfer surface
    const double foot_z = z + 0.5 * e;
    if (foot_z <= 0.0 && foot_z >= -c) {
      const Vec3 n1 = (inward + Vec3::UnitZ()) * std::sqrt(0.5);
      const double e2 = f2 - (c + z);
      if (e2 > 0.0) {
        const Vec3 n2 = (inward2 + Vec3::UnitZ()) * std::sqrt(0.5);
        offer_crease(e * std::sqrt(0.5), n1, e2 * std::sqrt(0.5), n2, Feature::kChamfer, out);
      } else {
        out.offer(e * std::sqrt(0.5), n1, Feature::kChamfer);
      }
    }
  }
  if (z <= -c && z >= -depth) {
    if (f2 > 0.0) {
      offer_crease(f, inward, f2, inward2, Feature::kWall, out);
    } else {
      out.offer(f, inward, Feature::kWall);
    }
  }
  if (z < -depth) {
    if (f < 0.0) {
      out.offer(-depth - z, Vec3::UnitZ(), Feature::kBottom);
    } else {
      const Vec3 to_corner = inward * f + Vec3::UnitZ() * (-depth - z);
      out.offer(to_corner.norm(), to_corner.normalized(), Feature::kBottom);
    }
  }
  return std::isfinite(out.depth);
}

void ContactModel::add_contact(const Vec3& point, const Vec3& normal, const Vec3& normal2,
                               double depth, const Vec3& slip, double height, Feature feature,
                               const Vec3& p, Evaluation& out, bool record) noexcept {
  const double kn = numerics_.normal_stiffness;
  const double kt = numerics_.tangential_stiffness;
  const double fn = kn * depth;
  // The constrained directions: the normal, and in a crease also normal2 (see Penetration).
  const Mat3 nn = normal * normal.transpose() + normal2 * normal2.transpose();
  const Vec3 st = slip - nn * slip;
  const Vec3 ft_trial = -kt * st;
  Vec3 force;
  Mat3 k;
  bool slipping = false;
  const double st_norm = st.norm();
  if (ft_trial.norm() <= mu_ * fn || st_norm < 1e-15) {
    force = fn * normal + ft_trial;
    k = kn * nn + kt * (Mat3::Identity() - nn);
  } else {
    slipping = true;
    const Vec3 s_hat = st / st_norm;
    force = fn * normal - mu_ * fn * s_hat;
    k = kn * nn - mu_ * kn * s_hat * normal.transpose() +
        (mu_ * fn / st_norm) * (Mat3::Identity() - nn - s_hat * s_hat.transpose());
  }
  const Vec3 lever = point - p;
  const Mat3 rx = cross_matrix(lever);
  out.wrench.head<3>() += force;
  out.wrench.tail<3>() += lever.cross(force);
  out.stiffness.topLeftCorner<3, 3>() += k;
  out.stiffness.topRightCorner<3, 3>() -= k * rx;
  out.stiffness.bottomLeftCorner<3, 3>() += rx * k;
  out.stiffness.bottomRightCorner<3, 3>() -= rx * k * rx;
  ++out.contacts;
  if (record) {
    samples_.push_back({point, force, normal, fn, height, feature, slipping});
  }
}

void ContactModel::evaluate(const Vec3& p, const Mat3& r, Evaluation& out, bool record) noexcept {
  ++evaluations_;
  out.wrench.setZero();
  out.stiffness.setZero();
  out.contacts = 0;
  if (record) samples_.clear();
  const double mu_fn_per_kt = mu_ / numerics_.tangential_stiffness;

  // Peg bottom outline against the block.
  for (std::size_t i = 0; i < peg_points_.size(); ++i) {
    Anchor& anchor = peg_anchors_[i];
    const Vec3 pt = p + r * peg_points_[i];
    Penetration pen;
    if (!block_penetration(pt, hole_, parts_, pen)) {
      if (out.commit) anchor.active = false;
      continue;
    }
    const Vec3 stuck_at = anchor.active ? anchor.value : Vec3(p_start_ + r_start_ * peg_points_[i]);
    add_contact(pt, pen.normal, pen.normal2, pen.depth, pt - stuck_at, 0.0, pen.feature, p, out,
                record);
    if (out.commit) {
      const ContactSample& s = samples_.back();
      anchor.active = true;
      anchor.value = stuck_at;
      if (s.slipping) {
        const Vec3 slip = pt - stuck_at;
        const Vec3 st =
            slip - slip.dot(pen.normal) * pen.normal - slip.dot(pen.normal2) * pen.normal2;
        anchor.value = pt - st.normalized() * (mu_fn_per_kt * s.normal_force);
      }
    }
  }

  // Hole edges against the peg prism.
  const double reach = peg_.half_size_mm() * std::sqrt(2.0) + 1e-6;
  const double length = parts_.peg_length_mm;
  for (std::size_t j = 0; j < rim_points_.size(); ++j) {
    Anchor& anchor = rim_anchors_[j];
    const Vec3& e = rim_points_[j];
    const Vec3 q = r.transpose() * (e - p);
    bool inside = q.z() >= 0.0 && q.z() <= length && q.head<2>().squaredNorm() <= reach * reach;
    SectionDistance sd{0.0, {1.0, 0.0}};
    if (inside) {
      sd = peg_.distance(q.head<2>());
      inside = sd.distance_mm < 0.0;
    }
    if (!inside) {
      if (out.commit) anchor.active = false;
      continue;
    }
    // The surface the edge pierced decides the contact's normal, and stays with the contact:
    // the nearest surface would turn an edge resting under the peg's bottom corner into a
    // spurious side push (the corner ambiguity of penalty contact).
    bool side = -sd.distance_mm < q.z();
    if (anchor.active) {
      side = anchor.side;
    } else {
      const Vec3 q0 = r_start_.transpose() * (e - p_start_);
      if (q0.z() < 0.0) {
        side = false;
      } else if (peg_.distance(q0.head<2>()).distance_mm >= 0.0) {
        side = true;
      }
    }
    // A convex edge pushes only within its normal cone. The chamfered wall's top edge lies
    // between the 45° chamfer and the vertical wall, so it can push the peg's side but never
    // straight up on its bottom face (the chamfer's own contact with the peg's corner does
    // that); the face-wall rim of a chamferless hole and the chamfer's top edge can do both.
    if (!side && rim_is_wall_top_[j] && parts_.chamfered()) {
      if (out.commit) anchor.active = false;
      continue;
    }
    const Vec3 normal =
        side ? Vec3(r * Vec3(-sd.outward.x(), -sd.outward.y(), 0.0)) : Vec3(r * Vec3::UnitZ());
    const double depth = side ? -sd.distance_mm : q.z();
    const Feature feature = side ? Feature::kRimOnSide : Feature::kRimUnderPeg;
    const Vec3 material =
        anchor.active ? anchor.value : Vec3(r_start_.transpose() * (e - p_start_));
    const Vec3 slip = (p + r * material) - e;
    add_contact(e, normal, Vec3::Zero(), depth, slip, q.z(), feature, p, out, record);
    if (out.commit) {
      const ContactSample& s = samples_.back();
      anchor.active = true;
      anchor.side = side;
      anchor.value = material;
      if (s.slipping) {
        const Vec3 st = slip - slip.dot(normal) * normal;
        const Vec3 w = e + st.normalized() * (mu_fn_per_kt * s.normal_force);
        anchor.value = r.transpose() * (w - p);
      }
    }
  }
}

bool ContactModel::penetrates(const Vec3& p, const Mat3& r) noexcept {
  for (const auto& local : peg_points_) {
    Penetration pen;
    if (block_penetration(p + r * local, hole_, parts_, pen)) return true;
  }
  const double reach = peg_.half_size_mm() * std::sqrt(2.0) + 1e-6;
  for (const auto& e : rim_points_) {
    const Vec3 q = r.transpose() * (e - p);
    if (q.z() < 0.0 || q.z() > parts_.peg_length_mm) continue;
    if (q.head<2>().squaredNorm() > reach * reach) continue;
    if (peg_.distance(q.head<2>()).distance_mm < 0.0) return true;
  }
  return false;
}

bool ContactModel::newton(const Vec3& p_cmd, const Mat3& r_cmd) noexcept {
  Evaluation ev;
  const double max_step_mm = 2.0 * numerics_.substep_mm;
  const double max_step_rad = 2.0 * numerics_.substep_deg * kRadPerDeg;
  // The angular spring in the wrist's frame: bending about its X/Y, twist about its Z.
  const Mat3 k_rot = r_cmd * Vec3(k_bend_, k_bend_, k_ang_).asDiagonal() * r_cmd.transpose();
  const Vec3 a_cmd = r_cmd * Vec3(0.0, 0.0, centre_mm_);  // where the support holds the centre
  for (int it = 0; it < numerics_.max_newton_iterations; ++it) {
    evaluate(p_, r_, ev, false);
    // The support: its linear spring acts at the compliance centre a up the peg's axis.
    const Vec3 a = r_ * Vec3(0.0, 0.0, centre_mm_);
    const Vec3 f_support = k_lin_ * ((p_cmd + a_cmd) - (p_ + a));
    Vec6 residual = ev.wrench;
    residual.head<3>() += f_support;
    residual.tail<3>() += k_rot * rotation_vector(r_cmd * r_.transpose()) + a.cross(f_support);
    if (residual.head<3>().norm() < numerics_.force_tolerance_lb &&
        residual.tail<3>().norm() < numerics_.moment_tolerance_lbmm) {
      return true;
    }
    const Mat3 ax = cross_matrix(a);
    Mat6 h = ev.stiffness;
    h.topLeftCorner<3, 3>() += k_lin_ * Mat3::Identity();
    h.topRightCorner<3, 3>() -= k_lin_ * ax;
    h.bottomLeftCorner<3, 3>() += k_lin_ * ax;
    h.bottomRightCorner<3, 3>() += k_rot - k_lin_ * ax * ax;
    Vec6 dq = h.partialPivLu().solve(residual);
    const double scale =
        std::max({1.0, dq.head<3>().norm() / max_step_mm, dq.tail<3>().norm() / max_step_rad});
    dq /= scale;
    p_ += dq.head<3>();
    r_ = rotation_matrix(dq.tail<3>()) * r_;
  }
  return false;
}

// One loaded substep from commanded `a` to `b`. Stick/slip switching can make Newton cycle;
// then the substep is halved (up to kMaxHalvings times) from the same committed state.
bool ContactModel::solve_substep(const Pose6& a, const Pose6& b, int halvings) noexcept {
  constexpr int kMaxHalvings = 4;
  p_start_ = p_;
  r_start_ = r_;
  const bool converged = newton(b.position(), rotation_of(b));
  if (!converged && halvings < kMaxHalvings) {
    p_ = p_start_;
    r_ = r_start_;
    const Pose6 mid = lerp(a, b, 0.5);
    const bool first = solve_substep(a, mid, halvings + 1);
    return solve_substep(mid, b, halvings + 1) && first;
  }
  Evaluation ev;
  ev.commit = true;
  evaluate(p_, r_, ev, true);
  return converged;
}

const ContactResult& ContactModel::move_to(const Pose6& target) noexcept {
  if (!finite(target)) {
    result_.converged = false;
    return result_;
  }
  bool converged = true;
  Pose6 from = commanded_;
  moved_ = false;
  while (true) {
    if (samples_.empty()) {
      // Free space: the actual pose is the commanded one. Look ahead in coarse steps for the
      // first pose that would touch; contact is then approached from the last free pose.
      const int n = steps_for(from, target, numerics_.free_step_mm, numerics_.free_step_deg);
      int k = 1;
      for (; k <= n; ++k) {
        const Pose6 c = lerp(from, target, static_cast<double>(k) / n);
        if (penetrates(c.position(), rotation_of(c))) break;
      }
      if (k > n) {
        p_ = target.position();
        r_ = rotation_of(target);
        moved_ = true;
        pushed_in_ = target.z_mm < from.z_mm;
        advance_ = 1.0;
        break;
      }
      from = lerp(from, target, static_cast<double>(k - 1) / n);
      p_ = from.position();
      r_ = rotation_of(from);
    }
    // Loaded: small substeps, each solved to equilibrium with friction committed.
    const int n = steps_for(from, target, numerics_.substep_mm, numerics_.substep_deg);
    int k = 1;
    for (; k <= n; ++k) {
      const Pose6 a = lerp(from, target, static_cast<double>(k - 1) / n);
      const Pose6 c = lerp(from, target, static_cast<double>(k) / n);
      const double z_before = p_.z();
      converged = solve_substep(a, c, 0) && converged;
      moved_ = true;
      pushed_in_ = c.z_mm < a.z_mm;
      advance_ = pushed_in_ ? (z_before - p_.z()) / (a.z_mm - c.z_mm) : 1.0;
      if (samples_.empty() && k < n) break;  // left contact: look ahead coarsely again
    }
    if (k >= n) break;
    from = lerp(from, target, static_cast<double>(k) / n);
  }
  commanded_ = target;
  classify();
  result_.converged = converged;
  return result_;
}

const ContactResult& ContactModel::probe_static(const Pose6& commanded) noexcept {
  const Vec3 axis = rotation_of(commanded) * Vec3::UnitZ();
  const double sin_tilt = std::hypot(axis.x(), axis.y());
  const double reach =
      peg_.half_size_mm() * (parts_.section == SectionKind::kCircular ? 1.0 : std::sqrt(2.0));
  Pose6 start = commanded;
  start.z_mm = std::max(commanded.z_mm, 0.0) + reach * sin_tilt + 1.0;
  reset(start);
  return move_to(commanded);
}

// Two-point contact that slips but lets the tip advance less than this share of the commanded
// descent is held by the geometry and advances only by deforming the contacts: wedged.
constexpr double kWedgeAdvance = 0.1;

// Classification order: nothing touching (free / inserted); the hole's bottom; side contacts
// (wall or rim on the peg's side): opposed ones are two-point, then jammed / wedged when
// friction held the peg while the last substep pushed it in (commanded z went down); chamfer; a
// hole edge under the peg's bottom face (rim); else the top face.
void ContactModel::classify() noexcept {
  ContactResult& res = result_;
  Vec3 force = Vec3::Zero();
  Vec3 moment = Vec3::Zero();
  double total_normal = 0.0;
  for (const auto& s : samples_) {
    force += s.force;
    moment += (s.point - p_).cross(s.force);
    total_normal += s.normal_force;
  }
  res.wrench_world.force_lb = force;
  res.wrench_world.moment_lbin = moment / kMmPerInch;
  res.wrench.force_lb = r_.transpose() * force;
  res.wrench.moment_lbin = r_.transpose() * moment / kMmPerInch;
  res.actual = pose_of(p_, r_);
  res.depth_mm = std::max(0.0, -p_.z());
  res.contacts = static_cast<int>(samples_.size());
  res.rim_contact_height_mm = 0.0;

  const double c = parts_.chamfer_width_mm;
  if (total_normal <= 1e-9) {
    res.state = p_.z() < -c ? ContactState::kInserted : ContactState::kFree;
    return;
  }
  // A feature counts when its contacts together carry a significant share of the load: a
  // load spread over many samples (the peg flat on the hole's bottom, a section lying along
  // the chamfer) is no less real for each sample's share being small.
  const double significant = std::max(1e-4, 0.02 * total_normal);
  double on_bottom = 0.0, on_chamfer = 0.0, on_rim = 0.0, on_side = 0.0;
  // Side contacts binned by the azimuth of their normal: opposed bins both loaded = two-point.
  constexpr int kBins = 12;
  std::array<double, kBins> by_azimuth{};
  bool stuck = false;
  double rim_height = 0.0;
  for (const ContactSample& s : samples_) {
    if (s.feature == Feature::kBottom) on_bottom += s.normal_force;
    if (s.feature == Feature::kChamfer) on_chamfer += s.normal_force;
    if (s.feature == Feature::kRimUnderPeg) on_rim += s.normal_force;
    if (!is_side_contact(s, c) || s.normal_force < 1e-9) continue;
    on_side += s.normal_force;
    stuck = stuck || (!s.slipping && s.normal_force >= significant);
    if (s.feature == Feature::kRimOnSide) rim_height = std::max(rim_height, s.height_on_peg);
    const double azimuth = std::atan2(s.normal.y(), s.normal.x());  // -pi..pi
    const int bin = static_cast<int>(std::floor((azimuth + kPi) / (2.0 * kPi) * kBins)) % kBins;
    by_azimuth[static_cast<std::size_t>(bin)] += s.normal_force;
  }
  bool opposed = false;
  for (int b = 0; b < kBins; ++b) {
    if (by_azimuth[static_cast<std::size_t>(b)] < significant) continue;
    for (int d = -1; d <= 1; ++d) {
      const int o = (b + kBins / 2 + d + kBins) % kBins;
      opposed = opposed || by_azimuth[static_cast<std::size_t>(o)] >= significant;
    }
  }
  const bool bottom = on_bottom >= significant;
  const bool chamfer = on_chamfer >= significant;
  const bool rim = on_rim >= significant;
  const bool side = on_side >= significant;
  if (bottom) {
    res.state = ContactState::kBottom;
  } else if (opposed) {
    res.rim_contact_height_mm = rim_height;
    if (!pushed_in_) {
      res.state = ContactState::kTwoPoint;
    } else if (stuck) {
      const bool wedge = rim_height < mu_ * parts_.peg_size_mm;
      res.state = wedge ? ContactState::kWedged : ContactState::kJammed;
    } else if (advance_ < kWedgeAdvance) {
      res.state = ContactState::kWedged;  // it advances only by deforming the contacts
    } else {
      res.state = ContactState::kTwoPoint;
    }
  } else if (side) {
    res.state = ContactState::kOnePoint;
  } else if (chamfer) {
    res.state = ContactState::kChamfer;
  } else if (rim) {
    res.state = ContactState::kRim;
  } else {
    res.state = ContactState::kFace;
  }
}

}  // namespace rac::sim
