#include "io/sim/simulated_cell.hpp"

#include <charconv>
#include <cstdio>

namespace rac::sim {
namespace {

std::vector<double> parse_numbers(std::string_view args) {
  std::vector<double> out;
  std::size_t i = 0;
  while (i < args.size()) {
    while (i < args.size() && (args[i] == ' ' || args[i] == '\t' || args[i] == ',')) ++i;
    if (i >= args.size()) break;
    std::size_t j = i;
    while (j < args.size() && args[j] != ' ' && args[j] != '\t' && args[j] != ',') ++j;
    double v = 0.0;
    const auto [p, ec] = std::from_chars(args.data() + i, args.data() + j, v);
    if (ec != std::errc() || p != args.data() + j || !std::isfinite(v)) return {};
    out.push_back(v);
    i = j;
  }
  return out;
}

std::string trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return std::string(s);
}

}  // namespace

SimulatedCell::SimulatedCell(const std::filesystem::path& config_dir, const std::string& parts,
                             const CellConfig& config, std::uint64_t seed)
    : config_dir_(config_dir),
      config_(config),
      model_(std::make_unique<ContactModel>(load_parts(config_dir, parts), config.support)),
      puma_(config.arm, seed * 3 + 1),
      sensor_(config.sensor, seed * 3 + 2),
      placement_rng_(seed * 3 + 3) {
  sensor_.set_stretch(config.stretch);
  place(0.0, 0.0, 0.0);
}

Pose6 SimulatedCell::start_pose(double dx, double dy, double drz) {
  std::normal_distribution<double> error(0.0, config_.repeatability_mm / 3.0);
  return {dx + error(placement_rng_),
          dy + error(placement_rng_),
          config_.start_height_mm,
          0.0,
          0.0,
          drz};
}

void SimulatedCell::place(double dx_mm, double dy_mm, double drz_deg) {
  place_dx_ = dx_mm;
  place_dy_ = dy_mm;
  place_drz_ = drz_deg;
  home();
}

void SimulatedCell::home() {
  truth_ = start_pose(place_dx_, place_dy_, place_drz_);
  model_->reset(truth_);
  (void)model_->move_to(truth_);
  puma_.reset_backlash();
  belief_.set_pose(val::Pose{0.0, 0.0, config_.start_height_mm, 0.0, 0.0, 0.0});
  publish(false, Eigen::Vector3d::Zero());
}

void SimulatedCell::set_parts(const std::string& name) {
  PartsConfig parts = load_parts(config_dir_, name);
  model_ = std::make_unique<ContactModel>(parts, config_.support);
  home();
}

void SimulatedCell::begin_alter(val::AlterMode mode) {
  belief_.begin_alter(mode);
  powered_ = true;
  publish(false, Eigen::Vector3d::Zero());
}

void SimulatedCell::apply(const val::Increment& values, val::AlterMode mode) {
  const val::Pose before = belief_.pose();
  belief_.apply(values, mode);
  const val::Pose after = belief_.pose();
  const PumaMotion::Vector6 commanded{after.x - before.x,   after.y - before.y,
                                      after.z - before.z,   after.rx - before.rx,
                                      after.ry - before.ry, after.rz - before.rz};
  const auto moved = puma_.execute(commanded);
  truth_.x_mm += moved[0];
  truth_.y_mm += moved[1];
  truth_.z_mm += moved[2];
  truth_.rx_deg += moved[3];
  truth_.ry_deg += moved[4];
  truth_.rz_deg += moved[5];
  (void)model_->move_to(truth_);
  publish(true, Eigen::Vector3d(moved[0], moved[1], moved[2]));
}

void SimulatedCell::publish(bool move, const Eigen::Vector3d& motion) noexcept {
  SensorEvent e;
  e.contact = model_->result().wrench;
  e.motion_mm = motion;
  e.rotation = rotation_of(model_->result().actual);
  e.move = move;
  e.powered = powered_;
  if (!events_.try_push(e)) ++dropped_;
}

Wrench6 SimulatedCell::sample() noexcept {
  while (auto e = events_.try_pop()) {
    sensor_.set_powered(e->powered);
    if (e->move) {
      sensor_.on_move(e->contact, e->motion_mm, e->rotation);
    } else {
      sensor_.set_static(e->contact, e->rotation);
    }
  }
  return sensor_.step();
}

std::optional<std::vector<std::string>> SimulatedCell::command(std::string_view verb,
                                                               std::string_view args,
                                                               bool alter_active) {
  const bool scenario = verb == "PARTS" || verb == "PLACE" || verb == "HOME";
  if (scenario && alter_active) return std::vector<std::string>{"*Program already executing*"};
  if (verb == "PARTS") {
    const std::string name = trimmed(args);
    try {
      set_parts(name);
    } catch (const ConfigError& e) {
      return std::vector<std::string>{std::string("*Invalid argument* ") + e.what()};
    }
    return std::vector<std::string>{"Parts " + name};
  }
  if (verb == "PLACE") {
    const auto v = parse_numbers(args);
    if (v.size() != 3) {
      return std::vector<std::string>{"*Invalid argument* PLACE takes dx dy drz [mm mm deg]"};
    }
    if (std::abs(v[0]) > 40.0 || std::abs(v[1]) > 40.0 || std::abs(v[2]) > 45.0) {
      return std::vector<std::string>{
          "*Invalid argument* PLACE offset beyond the block (|dx|,|dy| <= 40 mm, |drz| <= 45 deg)"};
    }
    place(v[0], v[1], v[2]);
    char buf[96];
    std::snprintf(buf, sizeof buf, "Placed at %.3f %.3f %.3f", v[0], v[1], v[2]);
    return std::vector<std::string>{buf};
  }
  if (verb == "HOME") {
    powered_ = false;
    home();
    return std::vector<std::string>{"Home"};
  }
  // Sensor faults act on the DSP, not on the scenario: allowed while ALTER runs.
  if (verb == "SENSOR") return dsp_faults_.command(args);
  if (verb == "TRUTH") {
    const auto& r = model_->result();
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "TRUTH x=%.4f y=%.4f z=%.4f rx=%.4f ry=%.4f rz=%.4f state=%s depth_mm=%.4f "
                  "fx=%.4f fy=%.4f fz=%.4f mx=%.4f my=%.4f mz=%.4f",
                  r.actual.x_mm, r.actual.y_mm, r.actual.z_mm, r.actual.rx_deg, r.actual.ry_deg,
                  r.actual.rz_deg, std::string(to_string(r.state)).c_str(), r.depth_mm,
                  r.wrench.fx(), r.wrench.fy(), r.wrench.fz(), r.wrench.mx(), r.wrench.my(),
                  r.wrench.mz());
    return std::vector<std::string>{buf};
  }
  return std::nullopt;
}

}  // namespace rac::sim
