// cellsim: the simulated assembly cell (see io/sim/cellsim.hpp for the subcommands).
#include <CLI/CLI.hpp>
#include <iostream>

#include "io/sim/config_error.hpp"
#include "io/sim/contact_model.hpp"
#include "io/sim/parts.hpp"
#include "io/sim/probe_command.hpp"

namespace {

struct ProbeOptions {
  std::string parts;
  std::string pose;
  std::string config_dir;
  double friction = -1.0;
  double linear = 15.0;
  double angular = 30.0;
};

int run_probe(const ProbeOptions& o) {
  using namespace rac::sim;
  PartsConfig parts = load_parts(find_config_dir(o.config_dir), o.parts);
  if (o.friction >= 0.0) parts.friction = o.friction;
  ContactModel model(parts, SupportStiffness{o.linear, o.angular});
  print_probe(model.probe_static(parse_pose(o.pose)), std::cout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cellsim: the simulated assembly cell (PUMA 761 under VAL II, JR3 sensor, parts)"};
  app.require_subcommand(1);
  ProbeOptions probe;
  auto* probe_cmd = app.add_subcommand("probe", "print the static contact equilibrium of a pose");
  probe_cmd->add_option("--parts", probe.parts, "parts name (config/cell/NAME.toml)")->required();
  probe_cmd->add_option("--pose", probe.pose, "commanded tip pose x,y,z,rx,ry,rz [mm, deg]")
      ->required();
  probe_cmd->add_option("--config-dir", probe.config_dir, "configuration directory");
  probe_cmd->add_option("--friction", probe.friction, "override the parts' friction coefficient")
      ->check(CLI::Range(0.0, 5.0));
  probe_cmd->add_option("--linear-stiffness", probe.linear, "support stiffness [lb/mm]")
      ->check(CLI::Range(0.1, 1000.0));
  probe_cmd->add_option("--angular-stiffness", probe.angular, "support stiffness [lb·in/deg]")
      ->check(CLI::Range(0.1, 10000.0));
  CLI11_PARSE(app, argc, argv);
  try {
    if (*probe_cmd) return run_probe(probe);
  } catch (const rac::sim::ConfigError& e) {
    std::cerr << "cellsim: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
