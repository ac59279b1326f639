#pragma once
// `rac run [--config-dir DIR] [--clock real|sim] [--socket PATH] [--profile NAME] [--out DIR]`:
// the daemon. It builds the cell from config/rac.toml — the simulated cell when
// sensor.source = "sim", the JR3 card and the serial lines otherwise — starts the loops and
// serves the operator console until SIGINT or SIGTERM. Campaigns run from the console write
// their reports under --out. With --desk [ADDR:]PORT it also serves the cell desk, a live view
// in the browser (rt/cell/desk), and prints "rac: desk on http://ADDR:PORT/". With --record DIR
// it records the sampler's stream from its first cycle into DIR (rt/cell/recording; a DIR
// that cannot be written ends rac with the reason before anything moves) until it stops.
#include <CLI/CLI.hpp>
#include <string>

namespace rac::cell {

class RunCommand {
 public:
  void add_to(CLI::App& app);
  [[nodiscard]] bool parsed() const { return sub_ != nullptr && sub_->parsed(); }
  int run();

 private:
  CLI::App* sub_ = nullptr;
  std::string config_dir_;
  std::string clock_ = "real";
  std::string socket_;
  std::string profile_;
  std::string out_dir_;  // "": [telemetry] dir of rac.toml, then /daemon
  std::string desk_;        // --desk [ADDR:]PORT ("" = [desk] listen in rac.toml)
  std::string desk_token_;  // --desk-token ("" = [desk] token)
  std::string record_dir_;  // --record DIR ("" = no recording at start)
  std::string units_ = "lb";  // --units: the console's display units (wrench)
};

}  // namespace rac::cell
