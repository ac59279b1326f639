// cellsim: the simulated assembly cell.
//   cellsim run   [--config-dir D] [--parts NAME] [--seed N] [--clock real|sim] [--clock-shm S]
//                 [--jr3-shm S] [--baud B] [--supervisor-baud B] [--period-ms P]
//                 [--place dx,dy,drz] [--fault SPEC]... [--calibrated] [--hold-until-joined]
//                 [--dsp-cpu N] [--dsp-priority P] [--val-cpu N] [--val-priority P]
//   cellsim probe --parts NAME --pose x,y,z,rx,ry,rz [--via POSE]... [--config-dir D] [--friction
//   MU]
//                 [--linear-stiffness K] [--angular-stiffness K] [--compliance-centre MM]
//   cellsim teach --parts NAME --out FILE [--config-dir D] [--seed N] [--prime]
// (io/sim/cell_process.hpp, probe_command.hpp and teach_command.hpp document each.)
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "cli/cli.hpp"
#include "io/sim/cell_config.hpp"
#include "io/sim/cell_process.hpp"
#include "io/sim/config_error.hpp"
#include "io/sim/contact_model.hpp"
#include "io/sim/parts.hpp"
#include "io/sim/probe_command.hpp"
#include "io/sim/teach_command.hpp"

namespace {

struct ProbeOptions {
  std::string parts;
  std::string pose;
  std::string config_dir;
  std::vector<std::string> via;
  double friction = -1.0;
  double linear = 0.0;
  double angular = 0.0;
  double compliance_centre = -1.0;  // <0: as configured
};

int run_probe(const ProbeOptions& o) {
  using namespace rac::sim;
  const auto dir = find_config_dir(o.config_dir);
  PartsConfig parts = load_parts(dir, o.parts);
  SupportStiffness support = load_cell_config(dir).support;
  if (o.friction >= 0.0) parts.friction = o.friction;
  if (o.linear > 0.0) support.linear_lb_per_mm = o.linear;
  if (o.angular > 0.0) support.angular_lbin_per_deg = o.angular;
  if (o.compliance_centre >= 0.0) support.compliance_centre_mm = o.compliance_centre;
  ContactModel model(parts, support);
  if (o.via.empty()) {
    print_probe(model.probe_static(parse_pose(o.pose)), std::cout);
    return 0;
  }
  // A path: straight down from free space onto the first via pose, then from pose to pose.
  (void)model.probe_static(parse_pose(o.via.front()));
  for (std::size_t i = 1; i < o.via.size(); ++i) (void)model.move_to(parse_pose(o.via[i]));
  print_probe(model.move_to(parse_pose(o.pose)), std::cout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cellsim: the simulated assembly cell (PUMA 761 under VAL II, JR3 sensor, parts)"};
  rac::cli::prepare(app, "cellsim");
  app.require_subcommand(1);

  ProbeOptions probe;
  auto* probe_cmd = app.add_subcommand("probe", "print the static contact equilibrium of a pose");
  probe_cmd->add_option("--parts", probe.parts, "parts name (config/cell/NAME.toml)")->required();
  probe_cmd->add_option("--pose", probe.pose, "commanded tip pose x,y,z,rx,ry,rz [mm, deg]")
      ->required();
  probe_cmd->add_option("--config-dir", probe.config_dir,
                        "configuration directory (default ./config, then the source tree's)");
  probe_cmd->add_option("--via", probe.via,
                        "reach --pose through these poses (repeatable; the first one from above)");
  probe_cmd->add_option("--friction", probe.friction, "override the parts' friction coefficient")
      ->check(CLI::Range(0.0, 5.0));
  probe_cmd->add_option("--linear-stiffness", probe.linear, "support stiffness [lb/mm]")
      ->check(CLI::Range(0.1, 1000.0));
  probe_cmd->add_option("--angular-stiffness", probe.angular, "support stiffness [lb·in/deg]")
      ->check(CLI::Range(0.1, 10000.0));
  probe_cmd
      ->add_option("--compliance-centre", probe.compliance_centre,
                   "height of the support's compliance centre above the tip [mm]")
      ->check(CLI::Range(0.0, 500.0));

  rac::sim::RunOptions run;
  std::string run_config_dir, place = "0,0,0";
  auto* run_cmd = app.add_subcommand("run", "run the cell: VAL II on ptys, JR3 DSP in shm");
  run_cmd->add_option("--config-dir", run_config_dir, "configuration directory");
  run_cmd->add_option("--parts", run.parts, "initial parts (config/cell/NAME.toml)");
  run_cmd->add_option("--seed", run.seed, "seed of every random draw (deterministic)");
  run_cmd->add_option("--clock", run.clock, "real, or sim (lock-step, cellsim masters it)")
      ->check(CLI::IsMember({"real", "sim"}));
  run_cmd->add_option("--clock-shm", run.clock_shm, "name of the lock-step clock's shm");
  run_cmd->add_option("--jr3-shm", run.jr3_shm, "name of the JR3 data area's shm");
  run_cmd->add_option("--baud", run.baud, "ALTER line baud rate (0: no wire time)")
      ->check(CLI::Range(0, 4000000));
  run_cmd->add_option("--supervisor-baud", run.supervisor_baud, "supervisor line baud rate")
      ->check(CLI::Range(1200, 4000000));
  run_cmd->add_flag("--hold-until-joined", run.hold_until_joined,
                    "sim clock: hold time at 0 until the first participant registers (a campaign "
                    "then starts at the same simulated instant however long its set-up takes)");
  run_cmd->add_option("--period-ms", run.period_ms, "ALTER period [ms]")
      ->check(CLI::Range(1.0, 1000.0));
  run_cmd->add_option("--place", place, "initial offset dx,dy,drz [mm, mm, deg]");
  run_cmd->add_option("--fault", run.faults, "VAL fault kind@cycle[:arg] (repeatable)");
  run_cmd->add_option("--dsp-cpu", run.dsp_cpu, "real clock: CPU of the JR3 DSP thread (-1: any)")
      ->check(CLI::Range(-1, 1023));
  run_cmd
      ->add_option("--dsp-priority", run.dsp_priority,
                   "real clock: SCHED_FIFO priority of the DSP thread (0: normal)")
      ->check(CLI::Range(0, 99));
  run_cmd->add_option("--val-cpu", run.val_cpu, "real clock: CPU of VAL's thread (-1: any)")
      ->check(CLI::Range(-1, 1023));
  run_cmd
      ->add_option("--val-priority", run.val_priority,
                   "real clock: SCHED_FIFO priority of VAL's thread (0: normal)")
      ->check(CLI::Range(0, 99));
  run_cmd
      ->add_option("--wire", run.wire,
                   "the lines created: socket (Unix socket cables, prompt under load) or pty")
      ->check(CLI::IsMember({"socket", "pty"}))
      ->capture_default_str();
  run_cmd->add_flag("--calibrated", run.calibrated, "start calibrated (no CALIBRATE needed)");

  rac::sim::TeachOptions teach;
  std::string teach_config_dir;
  auto* teach_cmd = app.add_subcommand("teach", "form the PKB in the cell, as the operator did");
  teach_cmd->add_option("--parts", teach.parts, "parts to teach on")->required();
  teach_cmd->add_option("--out", teach.out, "knowledge base file to write")->required();
  teach_cmd->add_option("--config-dir", teach_config_dir, "configuration directory");
  teach_cmd->add_option("--seed", teach.seed, "seed of the sensor physics");
  teach_cmd->add_flag("--prime", teach.prime, "add the 8 chamfer pairs (PKB')");

  RAC_CLI_PARSE(app, argc, argv);
  try {
    if (*probe_cmd) return run_probe(probe);
    if (*run_cmd) {
      run.config_dir = rac::sim::find_config_dir(run_config_dir);
      const auto p = rac::sim::parse_pose(place + ",0,0,0");
      run.place[0] = p.x_mm;
      run.place[1] = p.y_mm;
      run.place[2] = p.z_mm;
      return rac::sim::run_cell(run);
    }
    if (*teach_cmd) {
      teach.config_dir = rac::sim::find_config_dir(teach_config_dir);
      return rac::sim::run_teach(teach, std::cout);
    }
  } catch (const rac::sim::ConfigError& e) {
    std::cerr << "cellsim: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cellsim: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
