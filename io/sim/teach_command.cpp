#include "io/sim/teach_command.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "io/sim/cell_config.hpp"
#include "io/sim/contact_model.hpp"
#include "io/sim/sensor_physics.hpp"
#include "nnc/ft_scaling.hpp"
#include "nnc/kb_file.hpp"
#include "nnc/knowledge_base.hpp"
#include "nnc/motion.hpp"

namespace rac::sim {
namespace {

// A relieving motion may need more than one increment to show: a peg pressed on the rim is
// held there by friction (0.3 x 7.5 lb) while the wrist above it leans (its compliance centre
// is 150 mm up, cell.toml), and slips toward the hole only after ~1.2 mm of commanded travel:
// each candidate is tried up to this many times.
constexpr int kTrialRepeats = 5;

struct TeachCase {
  std::string name;
  bool square_peg = false;  // taught with the square peg of the same chamfer kind
  Pose6 start;              // in free space
  Pose6 approach;           // reached from start (free path), then pushed
  Pose6 push;               // per step
  int component;            // 0..5: fx fy fz mx my mz
  double level;             // |component| to reach [lb or lb·in]
  bool z_candidates;        // Z+ / Z- allowed as the relieving motion
  bool free_tilt = false;   // tilted in free space: the pattern is the load's weight, not contact
};

Pose6 add(const Pose6& a, const Pose6& b, double k = 1.0) {
  return {a.x_mm + k * b.x_mm,     a.y_mm + k * b.y_mm,     a.z_mm + k * b.z_mm,
          a.rx_deg + k * b.rx_deg, a.ry_deg + k * b.ry_deg, a.rz_deg + k * b.rz_deg};
}

Pose6 increment(nnc::Motion m) {
  const auto v = nnc::increment_of(m, nnc::MotionIncrements{});
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

// Section 8.2.2's procedure: the linear DOFs pressed against the block's faces (its top face
// for Z, the hole's wall, the block's vertical face within reach, for X and Y) up to the teach
// force bound; Rx and Ry tilted in free space (the load's weight is the pattern); Rz with the
// square peg twisted in its square hole up to the bound (lb·in).
std::vector<TeachCase> cases(const PartsConfig& parts, const TeachConfig& o, bool prime) {
  std::vector<TeachCase> c;
  const Pose6 none{};
  const double bound = o.force_bound_lb;
  c.push_back({"free space", false, {30, 0, 8}, {30, 0, 8}, none, 2, 0.0, false});
  // From the insertion's start height, in whole Z- increments: the first increment that
  // reaches the face presses the flat bottom into it (BRIEF: 0.4 mm into a surface gives
  // ~5-10 lb), so Z+ is taught at what that increment gives, not at the bound itself.
  c.push_back({"face: pressed down",
               false,
               {30, 25, 8},
               {30, 25, 8},
               increment(nnc::Motion::kZMinus),
               2,
               bound,
               true});
  const struct {
    const char* name;
    Pose6 push;
    int k;
  } walls[] = {{"wall on +X", increment(nnc::Motion::kXPlus), 0},
               {"wall on -X", increment(nnc::Motion::kXMinus), 0},
               {"wall on +Y", increment(nnc::Motion::kYPlus), 1},
               {"wall on -Y", increment(nnc::Motion::kYMinus), 1}};
  for (const auto& w : walls)
    c.push_back({w.name, false, {0, 0, 5}, {0, 0, -8}, w.push, w.k, bound, false});
  const struct {
    const char* name;
    Pose6 tilt;
    int k;
  } tilts[] = {{"tilted +Rx in free space", {0, 0, 0, 1, 0, 0}, 3},
               {"tilted -Rx in free space", {0, 0, 0, -1, 0, 0}, 3},
               {"tilted +Ry in free space", {0, 0, 0, 0, 1, 0}, 4},
               {"tilted -Ry in free space", {0, 0, 0, 0, -1, 0}, 4}};
  // High enough above the block (30 mm) that no tilt up to 90 deg brings the peg's edge down to
  // it: the pattern is the load's weight alone, whatever the tilt.
  const Pose6 free{30, 0, 30};
  for (const auto& t : tilts) {
    const Pose6 tilted = add(free, t.tilt, o.tilt_deg);
    c.push_back({t.name, false, free, tilted, none, t.k, 0.0, false, true});
  }
  c.push_back({"square twisted +Rz in its hole",
               true,
               {0, 0, 5},
               {0, 0, -8},
               increment(nnc::Motion::kRzPlus),
               5,
               bound,
               false});
  c.push_back({"square twisted -Rz in its hole",
               true,
               {0, 0, 5},
               {0, 0, -8},
               increment(nnc::Motion::kRzMinus),
               5,
               bound,
               false});
  if (!parts.chamfered()) {
    const double o = 0.4;  // one X step from the centre: the relieving move drops it in
    const struct {
      const char* name;
      double x, y;
    } rims[] = {{"rim: hole toward -X", o, 0},
                {"rim: hole toward +X", -o, 0},
                {"rim: hole toward -Y", 0, o},
                {"rim: hole toward +Y", 0, -o}};
    for (const auto& r : rims) {
      c.push_back({r.name, false, {r.x, r.y, 1}, {r.x, r.y, 1}, {0, 0, -0.1}, 2, 6.0, false});
    }
  } else if (prime) {
    const struct {
      const char* name;
      double x, y;
    } edges[] = {{"chamfer edge: hole toward -X", 1, 0},
                 {"chamfer edge: hole toward +X", -1, 0},
                 {"chamfer edge: hole toward -Y", 0, 1},
                 {"chamfer edge: hole toward +Y", 0, -1}};
    for (const auto& e : edges) {
      c.push_back({e.name, false, {e.x, e.y, 1}, {e.x, e.y, 1}, {0, 0, -0.1}, 2, 4.0, false});
    }
    const struct {
      const char* name;
      double rz, level;
    } corners[] = {{"chamfer corners: twisted +Rz, light", 3, 2.0},
                   {"chamfer corners: twisted -Rz, light", -3, 2.0},
                   {"chamfer corners: twisted +Rz, firm", 3, 5.0},
                   {"chamfer corners: twisted -Rz, firm", -3, 5.0}};
    for (const auto& k : corners) {
      c.push_back({k.name,
                   true,
                   {0, 0, 1, 0, 0, k.rz},
                   {0, 0, 1, 0, 0, k.rz},
                   {0, 0, -0.1},
                   2,
                   k.level,
                   false});
    }
  }
  return c;
}

// The settled sensor reading for a static contact wrench, tared: what the controller's
// spatial pattern is (mean of the last 32 ms after a 0.5 s settle).
Wrench6 steady_pattern(SensorPhysics& sensor, const ContactResult& r, const Wrench6& tare) {
  sensor.on_move(r.wrench, Eigen::Vector3d::Zero(), rotation_of(r.actual));
  Wrench6 sum = Wrench6::Zero();
  constexpr int kSettle = 4000, kWindow = 256;
  for (int i = 0; i < kSettle; ++i) {
    const Wrench6 s = sensor.step();
    if (i >= kSettle - kWindow) sum += s;
  }
  return sum / kWindow - tare;
}

Wrench6 tare_in_free_space(SensorPhysics& sensor) {
  sensor.set_static(Wrench{}, Eigen::Matrix3d::Identity());
  Wrench6 sum = Wrench6::Zero();
  for (int i = 0; i < 256; ++i) sum += sensor.step();
  return sum / 256.0;
}

// The load's weight as the sensor reads it in orientation `r`, less the upright tare: what a
// tilt in free space shows (no contact).
Wrench6 weight_change(const SensorPhysicsConfig& config, const Pose6& pose) {
  SensorPhysics s(config, 0);
  s.set_static(Wrench{}, Eigen::Matrix3d::Identity());
  const Wrench6 upright = s.gravity();
  s.set_static(Wrench{}, rotation_of(pose));
  return s.gravity() - upright;
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

PartsConfig square_of(const PartsConfig& parts) {
  PartsConfig s = parts;
  s.section = SectionKind::kSquare;
  s.name = "square (teaching Rz)";
  return s;
}

}  // namespace

namespace {

// The motion after which F is smallest, tried from copies of the taught state (each candidate
// up to kTrialRepeats increments). A free-space tilt has no contact: its F is the weight's
// change, which only a rotation back relieves.
nnc::Motion relieving_motion(const TeachCase& t, const ContactModel& model, const Pose6& cmd,
                             const SensorPhysicsConfig& sensor, double& best_f) {
  nnc::Motion best = nnc::Motion::kZMinus;
  best_f = std::numeric_limits<double>::infinity();
  for (std::size_t m = 0; m < nnc::kMotionCount; ++m) {
    const auto motion = static_cast<nnc::Motion>(m);
    const bool z = motion == nnc::Motion::kZPlus || motion == nnc::Motion::kZMinus;
    if (z && !t.z_candidates) continue;
    ContactModel trial = model;
    double f = std::numeric_limits<double>::infinity();
    for (int rep = 1; rep <= kTrialRepeats; ++rep) {
      const Pose6 to = add(cmd, increment(motion), rep);
      f = std::min(
          f, t.free_tilt ? weight_change(sensor, to).norm() : trial.move_to(to).wrench.magnitude());
    }
    if (f < best_f) {
      best_f = f;
      best = motion;
    }
  }
  return best;
}

}  // namespace

int run_teach(const TeachOptions& o, std::ostream& log) {
  const PartsConfig parts = load_parts(o.config_dir, o.parts);
  if (o.prime && !parts.chamfered()) {
    throw ConfigError("--prime: PKB' chamfer pairs need chamfered parts, not " + o.parts);
  }
  const CellConfig cell = load_cell_config(o.config_dir);
  SensorPhysics sensor(cell.sensor, o.seed);
  const nnc::FtScaling scaling;
  nnc::KnowledgeBase kb;
  kb.set_scaling(scaling);

  for (const TeachCase& t : cases(parts, cell.teach, o.prime)) {
    ContactModel model(t.square_peg ? square_of(parts) : parts, cell.support);
    model.reset(t.start);
    Pose6 cmd = t.approach;
    const ContactResult* r = &model.move_to(cmd);
    for (int step = 0; step < 2000 && std::abs(r->wrench[t.component]) < t.level; ++step) {
      cmd = add(cmd, t.push);
      r = &model.move_to(cmd);
    }
    if (std::abs(r->wrench[t.component]) < t.level) {
      throw ConfigError("teach " + t.name + ": the component never reached its level");
    }
    const Wrench6 tare = tare_in_free_space(sensor);
    const Wrench6 pattern = steady_pattern(sensor, *r, tare);
    int dominant = 0;
    for (int k = 0; k < 6; ++k)
      dominant = std::abs(pattern[k]) > std::abs(pattern[dominant]) ? k : dominant;
    const bool taught = t.level > 0.0 || t.free_tilt;
    if (taught && dominant != t.component) {
      throw ConfigError("teach " + t.name + ": component " + std::to_string(dominant) +
                        " dominates, not " + std::to_string(t.component));
    }
    const double f_before =
        t.free_tilt ? weight_change(cell.sensor, cmd).norm() : r->wrench.magnitude();
    double best_f = f_before;
    const nnc::Motion best =
        taught ? relieving_motion(t, model, cmd, cell.sensor, best_f) : nnc::Motion::kZMinus;
    nnc::Wrench w;
    for (int k = 0; k < 6; ++k) w[k] = pattern[k];
    kb.add_primitive(scaling.scale(w).values, best);
    char line[256];
    std::snprintf(line, sizeof line,
                  "%-38s (%7.3f %7.3f %7.3f %7.3f %7.3f %7.3f) -> %-3s  F %.2f -> %.2f\n",
                  t.name.c_str(), pattern[0], pattern[1], pattern[2], pattern[3], pattern[4],
                  pattern[5], std::string(nnc::to_string(best)).c_str(), f_before, best_f);
    log << line;
  }
  const std::string header =
      "RAC knowledge base: PKB" + std::string(o.prime ? "'" : "") +
      " TAUGHT in the simulated cell by\n" + "`cellsim teach --parts " + o.parts +
      (o.prime ? " --prime" : "") + " --seed " + std::to_string(o.seed) +
      "` with [teach] force_bound_lb = " + format_number(cell.teach.force_bound_lb) +
      ", tilt_deg = " + format_number(cell.teach.tilt_deg) + " (cell.toml)\n" +
      "(io/sim/teach_command.hpp: press, settle, pick the\n" +
      "relieving motion by trial). Wrench: what the environment exerts on the peg, tool frame,\n" +
      "about the tip; pressing down gives fz > 0.";
  nnc::save_knowledge_base(kb, o.out, header);
  log << "wrote " << kb.size() << " pairs to " << o.out.string() << "\n";
  return 0;
}

}  // namespace rac::sim
