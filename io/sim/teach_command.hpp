#pragma once
// `cellsim teach`: forms a primitive knowledge base in the simulated cell the way the cell's
// operator did, and writes it in the NNC's knowledge-base format (nnc/kb_file.hpp).
//
// Procedure (the thesis's Section 8.2.2), for each taught case: start in free space, tare the
// sensor there (the mean of a settled window, so gravity and drift leave the pattern), then
// press the peg in the arm's own increments (0.4 mm / 0.2 deg, what ALTER moves it by; 0.1 mm
// for the rim and chamfer cases) and stop at the first increment whose dominant component
// reaches the teach force bound (cell.toml [teach] force_bound_lb, lb or lb·in, below the 15 lb
// force limit): so a stiff contact (the flat face) is taught at what one increment gives, a soft
// one (the peg leaning on the wall) close to the bound;
// let the transient settle (0.5 s of 8 kHz sensor physics, noise included) and record the mean over
// the last 32 ms as the spatial pattern; then try every candidate motion (one to five increments
// of 0.4 mm / 0.2 deg: a peg on the rim drags by friction before it drops in) from a copy of that
// state and pair the pattern with the motion after which the wrench magnitude F is smallest:
// the motion that relieves it. So the sign of each motion comes from the physics and the
// sensor convention, not from a table.
//   free space (30 mm off the hole, 8 mm up)                 -> always Z-
//   each linear DOF pressed against a face of the block, to the bound:
//     Z: lowered onto the top face from the start height (8 mm) -> candidates: all 12 (Z+)
//     X, Y: inside the hole (8 mm deep), pushed into the +X, -X, +Y, -Y wall (the block's
//       vertical face within the peg's reach)
//   Rx, Ry: tilted in free space by [teach] tilt_deg either way: the pattern is the change of
//     the load's weight (BRIEF: 1.2 lb, 60 mm up the tool) in the tool frame; relieved by the
//     rotation back
//   Rz: a square peg (same chamfer kind) twisted about Z in its square hole, to the bound
//   chamferless parts: resting on the rim 0.4 mm off the hole toward ±X, ±Y, fz = 6 lb
//   --prime (chamfered parts): the edge on the chamfer 1 mm off toward ±X, ±Y (fz = 4 lb),
//     and a square peg twisted ±3 deg with its corners on the chamfer, light and firm
//     (fz = 2 and 5 lb): PKB'
// Candidates are all motions but Z± except for the face (a Z move is never a correction).
// Each case prints one line: name, pattern (lb, lb·in), motion, F before and after.
//
// Setup-time tool: allocates, prints; deterministic for a seed.
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>

namespace rac::sim {

struct TeachOptions {
  std::filesystem::path config_dir;
  std::string parts;
  std::filesystem::path out;
  std::uint64_t seed = 1;
  bool prime = false;  ///< add the 8 chamfer pairs (PKB'), chamfered parts only
};

/// Runs the procedure, prints a line per case to `log`, writes options.out.
/// @return 0. @throw ConfigError (parts, cell.toml, a case that cannot reach its level or whose
/// dominant component is not the intended one), nnc::KnowledgeBaseError (writing).
int run_teach(const TeachOptions& options, std::ostream& log);

}  // namespace rac::sim
