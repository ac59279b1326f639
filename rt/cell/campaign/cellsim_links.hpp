#pragma once
// The links to a simulated cell: cellsim started as a child process, its lock-step clock
// (or the real clock), its JR3 data area and both serial lines, ready for a CellController.
// (The simulated cell itself, the arm and the contact model inside cellsim, is
// rac::sim::SimulatedCell in io/sim; this is only the host's end of it.)
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/jr3/mapping.hpp"
#include "rt/cell/campaign/cellsim_process.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::cell {

struct CellsimOptions {
  std::filesystem::path config_dir;
  std::string parts = "circular-chamfered";
  std::uint64_t seed = 1;
  std::string clock = "sim";  // sim | real
  std::filesystem::path log_file;
};

/// cellsim's thread placement on the real clock: the DSP thread on the sampler's CPU just
/// below its priority, VAL's thread on the ALTER thread's CPU just below it
/// (io/sim/cell_process.hpp).
std::vector<std::string> simulator_placement(const ThreadsConfig& threads);

class CellsimLinks {
 public:
  /// Starts cellsim and opens its links. @throw CellsimError, rt::SharedMemoryError
  CellsimLinks(const CellsimOptions& options, const RacConfig& config);
  /// The links, once: the controller takes the serial lines.
  CellLinks take_links();
  void stop() { process_->stop(); }

 private:
  std::unique_ptr<CellsimProcess> process_;
  std::optional<rt::SimClock> sim_clock_;
  jr3::MappedArea jr3_;
  const RacConfig& config_;
};

}  // namespace rac::cell
