#include "rt/cell/config/learning_profile_file.hpp"

#include "nnc/errors.hpp"
#include "rt/cell/config/rac_config.hpp"

namespace rac::cell {
namespace {

void read_network(TomlReader r, nnc::FamParams& p) {
  r.number("alpha", p.alpha, 1e-9, 10);
  r.number("beta", p.beta, 1e-6, 1);
  r.number("rho_a", p.rho_a, 0, 1);
  r.number("rho_ab", p.rho_ab, 0, 1);
  r.number("rho_b", p.rho_b, 0, 1);
  r.number("epsilon", p.epsilon, 0, 1);
  r.integer("epochs", p.epochs, 1, 100);
  r.reject_unknown_keys();
}

void read_selection(TomlReader r, nnc::SelectionRules& s) {
  r.number("learn_factor", s.learn_factor, 1e-6, 1);
  r.number("force_limit", s.force_limit, 0.1, 100);
  r.boolean("reject_insertion_axis", s.reject_insertion_axis);
  r.boolean("reject_free_space", s.reject_free_space);
  r.reject_unknown_keys();
}

void read_guards(TomlReader r, LearningGuards& g) {
  r.boolean("free_space_rule", g.free_space_rule);
  r.boolean("reject_contact_loss", g.reject_contact_loss);
  r.boolean("reject_lift", g.reject_lift);
  r.number("min_f_before_lb", g.min_f_before_lb, 0, 15);
  r.boolean("consistent_direction", g.consistent_direction);
  r.number("prune_duplicates_distance", g.prune_duplicates_distance, 0, 12);
  r.boolean("reflex_when_unsure", g.reflex_when_unsure);
  r.boolean("lateral_before_lift", g.lateral_before_lift);
  r.boolean("lateral_after_lift", g.lateral_after_lift);
  r.boolean("twist_after_lift", g.twist_after_lift);
  r.boolean("reject_reversal", g.reject_reversal);
  r.boolean("act_with_the_cue", g.act_with_the_cue);
  r.reject_unknown_keys();
}

void read_exploration(TomlReader r, ExplorationConfig& e) {
  r.boolean("enabled", e.enabled);
  r.number("pitch_mm", e.pitch_mm, 0.05, 10);
  r.number("step_mm", e.step_mm, 0.05, 2);
  r.number("max_radius_mm", e.max_radius_mm, 0.5, 20);
  r.number("contact_force_lb", e.contact_force_lb, 0.2, 10);
  r.number("cue_lateral_lb", e.cue_lateral_lb, 0.05, 10);
  r.number("cue_ratio", e.cue_ratio, 0.05, 5);
  r.reject_unknown_keys();
}

}  // namespace

CellProfile load_profile(const std::filesystem::path& file) {
  const toml::table root = parse_toml_file(file);
  TomlReader r(file, root);
  CellProfile p;
  p.name = file.stem().string();
  r.text("name", p.name);
  std::string description;  // free text for people; not used
  r.text("description", description);
  read_network(r.table("network"), p.learning.network);
  read_selection(r.table("selection"), p.learning.selection);
  std::string retrain = std::string(nnc::to_string(p.learning.retrain));
  r.text("retrain", retrain);
  const auto mode = nnc::parse_retrain_mode(retrain);
  if (!mode) r.fail("retrain", "must be \"full\" or \"incremental\"");
  p.learning.retrain = *mode;
  int capacity = static_cast<int>(p.learning.kb_capacity);
  r.integer("kb_capacity", capacity, 12, 100000);
  p.learning.kb_capacity = static_cast<std::size_t>(capacity);
  TomlReader inc = r.table("increments");
  inc.number("linear_mm", p.increments.linear_mm, 0.01, 5);
  inc.number("angular_deg", p.increments.angular_deg, 0.01, 5);
  inc.reject_unknown_keys();
  read_guards(r.table("guards"), p.guards);
  read_exploration(r.table("exploration"), p.exploration);
  TomlReader ins = r.table("insertion");
  ins.integer("oscillation_steps", p.insertion.oscillation_steps, 4, 10000);
  ins.number("free_space_lb", p.insertion.free_space_lb, 0.0, 5);
  if (ins.has("adaptive_settle")) {
    bool adaptive = false;
    ins.boolean("adaptive_settle", adaptive);
    p.insertion.adaptive_settle = adaptive;
  }
  ins.reject_unknown_keys();
  r.reject_unknown_keys();
  try {
    nnc::validate(p.learning);
  } catch (const nnc::ParameterError& e) {
    throw ConfigError(file.string() + ": " + e.what());
  }
  return p;
}

InsertionConfig with_profile(InsertionConfig insertion, const CellProfile& profile) {
  if (profile.insertion.oscillation_steps > 0)
    insertion.oscillation_steps = profile.insertion.oscillation_steps;
  if (profile.insertion.free_space_lb >= 0)
    insertion.free_space_lb = profile.insertion.free_space_lb;
  return insertion;
}

SensorConfig with_profile(SensorConfig sensor, const CellProfile& profile) {
  if (profile.insertion.adaptive_settle)
    sensor.adaptive_settle = *profile.insertion.adaptive_settle;
  return sensor;
}

std::filesystem::path profile_path(const std::filesystem::path& config_dir,
                                   const std::string& name) {
  if (name.find('/') != std::string::npos || name.ends_with(".toml")) return name;
  return config_dir / "profiles" / (name + ".toml");
}

}  // namespace rac::cell
