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

// A relieving motion may need more than one increment to show (a peg on the rim drags on the
// face by friction before it drops in): each candidate is tried up to this many times.
constexpr int kTrialRepeats = 3;

struct TeachCase {
  std::string name;
  bool square_peg = false;  // taught with the square peg of the same chamfer kind
  Pose6 start;              // in free space
  Pose6 approach;           // reached from start (free path), then pushed
  Pose6 push;               // per step
  int component;            // 0..5: fx fy fz mx my mz
  double level;             // |component| to reach [lb or lb·in]
  bool z_candidates;        // Z+ / Z- allowed as the relieving motion
};

Pose6 add(const Pose6& a, const Pose6& b, double k = 1.0) {
  return {a.x_mm + k * b.x_mm,     a.y_mm + k * b.y_mm,     a.z_mm + k * b.z_mm,
          a.rx_deg + k * b.rx_deg, a.ry_deg + k * b.ry_deg, a.rz_deg + k * b.rz_deg};
}

Pose6 increment(nnc::Motion m) {
  const auto v = nnc::increment_of(m, nnc::MotionIncrements{});
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

std::vector<TeachCase> cases(const PartsConfig& parts, bool prime) {
  std::vector<TeachCase> c;
  const Pose6 none{};
  c.push_back({"free space", false, {30, 0, 8}, {30, 0, 8}, none, 2, 0.0, false});
  c.push_back({"face: pressed down", false, {30, 25, 1}, {30, 25, 1}, {0, 0, -0.1}, 2, 7.5, true});
  const struct {
    const char* name;
    Pose6 push;
    int k;
  } walls[] = {{"wall on +X", {0.1, 0, 0}, 0},
               {"wall on -X", {-0.1, 0, 0}, 0},
               {"wall on +Y", {0, 0.1, 0}, 1},
               {"wall on -Y", {0, -0.1, 0}, 1}};
  for (const auto& w : walls)
    c.push_back({w.name, false, {0, 0, 5}, {0, 0, -8}, w.push, w.k, 7.5, false});
  const struct {
    const char* name;
    Pose6 push;
    int k;
  } tilts[] = {{"tilted +Rx in the hole", {0, 0, 0, 0.1, 0, 0}, 3},
               {"tilted -Rx in the hole", {0, 0, 0, -0.1, 0, 0}, 3},
               {"tilted +Ry in the hole", {0, 0, 0, 0, 0.1, 0}, 4},
               {"tilted -Ry in the hole", {0, 0, 0, 0, -0.1, 0}, 4}};
  for (const auto& t : tilts)
    c.push_back({t.name, false, {0, 0, 5}, {0, 0, -10}, t.push, t.k, 7.5, false});
  c.push_back({"square twisted +Rz in its hole",
               true,
               {0, 0, 5},
               {0, 0, -8},
               {0, 0, 0, 0, 0, 0.1},
               5,
               7.5,
               false});
  c.push_back({"square twisted -Rz in its hole",
               true,
               {0, 0, 5},
               {0, 0, -8},
               {0, 0, 0, 0, 0, -0.1},
               5,
               7.5,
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

PartsConfig square_of(const PartsConfig& parts) {
  PartsConfig s = parts;
  s.section = SectionKind::kSquare;
  s.name = "square (teaching Rz)";
  return s;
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

  for (const TeachCase& t : cases(parts, o.prime)) {
    ContactModel model(t.square_peg ? square_of(parts) : parts, cell.support);
    model.reset(t.start);
    Pose6 cmd = t.approach;
    const ContactResult* r = &model.move_to(cmd);
    for (int step = 0; step < 400 && std::abs(r->wrench[t.component]) < t.level; ++step) {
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
    if (t.level > 0.0 && dominant != t.component) {
      throw ConfigError("teach " + t.name + ": component " + std::to_string(dominant) +
                        " dominates, not " + std::to_string(t.component));
    }
    nnc::Motion best = nnc::Motion::kZMinus;
    double best_f = std::numeric_limits<double>::infinity();
    const double f_before = r->wrench.magnitude();
    if (t.level > 0.0) {
      for (std::size_t m = 0; m < nnc::kMotionCount; ++m) {
        const auto motion = static_cast<nnc::Motion>(m);
        const bool z = motion == nnc::Motion::kZPlus || motion == nnc::Motion::kZMinus;
        if (z && !t.z_candidates) continue;
        ContactModel trial = model;
        double f = std::numeric_limits<double>::infinity();
        for (int rep = 1; rep <= kTrialRepeats; ++rep) {
          f = std::min(f, trial.move_to(add(cmd, increment(motion), rep)).wrench.magnitude());
        }
        if (f < best_f) {
          best_f = f;
          best = motion;
        }
      }
    } else {
      best_f = f_before;
    }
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
      "` (io/sim/teach_command.hpp: press, settle, pick the\n" +
      "relieving motion by trial). Wrench: what the environment exerts on the peg, tool frame,\n" +
      "about the tip; pressing down gives fz > 0.";
  nnc::save_knowledge_base(kb, o.out, header);
  log << "wrote " << kb.size() << " pairs to " << o.out.string() << "\n";
  return 0;
}

}  // namespace rac::sim
