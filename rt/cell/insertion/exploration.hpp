#pragma once
// The exploration stage the original left out (its stage 3): when the peg rests on the flat
// face with no lateral cue, search the surface under force control — an Archimedean spiral
// around the start point at a bounded contact force — until a chamfer or rim cue appears,
// then hand over to the NNC.
//
// One call per step: next() looks at the steady wrench and says whether exploration still
// has the step (and which primitive motion makes it), or hands over. The spiral is followed
// with the 12 primitive motions only (the arm moves by ALTER increments): each step picks the
// X or Y motion that brings the tip closest to the next point on the spiral; fz is held near
// contact_force_lb by interleaving Z- (too light: surface lost) and Z+ (too hard) steps.
#include <optional>

#include "nnc/motion.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/insertion/cell_ports.hpp"

namespace rac::cell {

class Explorer {
 public:
  Explorer(const ExplorationConfig& config, const nnc::MotionIncrements& increments);

  /// Starts a new search around the current position.
  void reset();
  /// @param steady the steady wrench now; @param free_space no contact
  /// @return the next exploration motion, or nullopt to hand over to the NNC (a lateral cue,
  ///         or nothing to explore: free space above the part, or the search area is used up).
  std::optional<nnc::Motion> next(const Wrench& steady, bool free_space);
  /// Whether the face was ever touched during this search (a flat-face pattern was seen).
  [[nodiscard]] bool searching() const noexcept { return searching_; }
  [[nodiscard]] bool exhausted() const noexcept { return exhausted_; }

 private:
  ExplorationConfig config_;
  nnc::MotionIncrements increments_;
  double x_ = 0, y_ = 0;  // commanded offset from the search start [mm]
  double theta_ = 0;      // spiral parameter [rad]
  bool searching_ = false;
  bool exhausted_ = false;
};

}  // namespace rac::cell
