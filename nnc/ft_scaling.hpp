#pragma once
// F/T scaling: a wrench [lb, lb·in] becomes the 6 network inputs in [0, 1].
//
// Per axis k: value = 0.5 + w_k / (2 · full_scale_k), so 0.5 means no force and ±full_scale
// land on 1 and 0. A reading beyond full scale is clamped to the end of the range AND flagged
// (the networks themselves never clamp: they reject inputs outside [0, 1]). A non-finite
// reading (NaN, inf) is not scaled at all: the result says so and the caller must not use it.
//
// Thread rules: FtScaling is a plain value; scale() and unscale() are real-time safe (no
// allocation, no lock, no throw).
#include <array>
#include <cstdint>

#include "nnc/wrench.hpp"

namespace rac::nnc {

/// One scaled spatial pattern: the 6 inputs of ART_a, before complement coding.
using Pattern = Eigen::Matrix<double, 6, 1>;

struct ScaledPattern {
  Pattern values = Pattern::Constant(0.5);  ///< in [0, 1] when finite is true
  std::uint8_t clamped_mask = 0;  ///< bit k set: axis k was beyond ±full scale and clamped
  bool finite = true;             ///< false: some reading was NaN/inf; values are meaningless
  [[nodiscard]] bool clamped() const noexcept { return clamped_mask != 0; }
};

struct FtScaling {
  /// Full scale per axis: fx fy fz [lb], mx my mz [lb·in]. BRIEF: the controller's 15 lb limit
  /// (and, by project choice, 15 lb·in for moments) is the end of the NNC's input scale.
  std::array<double, 6> full_scale = {15.0, 15.0, 15.0, 15.0, 15.0, 15.0};

  /// Wrench -> pattern (see the file comment). Real-time safe.
  [[nodiscard]] ScaledPattern scale(const Wrench& w) const noexcept;
  /// Pattern -> wrench (the inverse for unclamped values), for display and for files.
  [[nodiscard]] Wrench unscale(const Pattern& p) const noexcept;
};

/// Throws ParameterError unless every full scale is finite and > 0 (names the axis).
void validate(const FtScaling& scaling);

}  // namespace rac::nnc
