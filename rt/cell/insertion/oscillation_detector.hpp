#pragma once
// Recognises an insertion that goes back and forth without progress: within the last N steps
// the depth did not improve by `progress_mm`, at least `min_reversals` motions were undone by
// their opposite (X+ then X-, ...), and no lateral or rotational axis moved on by `min_net`
// steps net. The last condition tells a search from a limit cycle: aligning a rotation of a
// few degrees takes dozens of 0.22 deg Rz steps with lifts (Z+/Z-) between them, and that is
// progress, not oscillation. A real oscillation is stopped and reported as "oscillation"
// rather than left to run into its step limit.
#include <array>
#include <cstddef>
#include <vector>

#include "nnc/motion.hpp"

namespace rac::cell {

class OscillationDetector {
 public:
  /// @param window steps looked at (>= 4); @param progress_mm depth gain that counts as progress
  /// @param min_reversals, min_net: 0 = window / 4
  explicit OscillationDetector(std::size_t window, double progress_mm = 0.2,
                               std::size_t min_reversals = 0, std::size_t min_net = 0);

  /// Records one step (its motion and the depth below the top face after it [mm]).
  /// @return true when the last `window` steps oscillate.
  bool record(nnc::Motion motion, double depth_mm);
  void reset();

 private:
  struct Step {
    nnc::Motion motion;
    double depth_mm;
  };
  std::size_t window_;
  double progress_mm_;
  std::size_t min_reversals_;
  std::size_t min_net_;
  std::vector<Step> steps_;  // ring of the last window_ steps
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

}  // namespace rac::cell
