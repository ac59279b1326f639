#pragma once
// The JR3 DSP's cascade of six low-pass filters, as RAC emulates it. The card does not publish
// its filter type or order (BRIEF), so this file is the one place that chooses and documents it.
//
// Choice: every stage is a 2nd-order Butterworth low-pass (one biquad, bilinear transform with
// the cut-off pre-warped, direct form I in double precision), run at its own update rate.
//   stage k (k = 1..6) = filter[k] of the memory map
//   update rate r_k = 8000 / 4^(k-1) Hz      (8000, 2000, 500, 125, 31.25, 7.8125)
//   cut-off     f_k = r_k / 16               (500, 125, 31.25, 7.81, 1.95, 0.488 Hz)
//   input: stage 1 takes filter[0] (decoupled, offset-removed, unfiltered) at 8 kHz; stage k
//   (k >= 2) takes every 4th output of stage k-1, namely the one stage k-1 produced on the very
//   sample stage k updates (decimation by 4, no extra delay).
//   Stage k updates on the 8 kHz sample n (n = 0, 1, ...) when (n + 1) is a multiple of
//   4^(k-1); between updates its output holds.
// Why this choice:
//  - DC gain exactly 1, no overshoot to speak of (4.3 % for a step), and a short delay: the
//    50 % point of a step comes ~0.23/f_k after it at the stage's own output, ~0.3/f_k after
//    the whole cascade up to k (BRIEF's rule of thumb 1/f_k is a pessimistic bound).
//  - At 4·f_k it attenuates ~24 dB (the spec asks at least 12 dB).
//  - Aliasing at each decimation: the nearest frequency that folds into stage k's pass band is
//    r_k - f_k = 3.75·f_(k-1), which stage k-1 has already attenuated by ~23 dB (and stage k-2
//    a little more); good enough for a force signal whose content the arm limits to ~25 Hz.
//  - Cheap: averaged over stages, 1.33 biquad updates per channel per 8 kHz sample.
// Causal by construction: an output depends only on inputs up to its own sample.
//
// Thread rule: one thread (the DSP loop). RT safe: no allocation, no lock; fixed-size Eigen.
#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace rac::jr3 {

/// Six channels of one filter stage (fx fy fz mx my mz), in whatever unit the caller feeds.
using Channels = Eigen::Array<double, 6, 1>;

struct BiquadCoefficients {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;  // y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2
};

/// 2nd-order Butterworth low-pass by the bilinear transform, cut-off pre-warped.
/// Requires 0 < cutoff_hz < sample_hz / 2.
BiquadCoefficients butterworth_lowpass(double cutoff_hz, double sample_hz) noexcept;

class FilterChain {
 public:
  static constexpr int kStages = 6;

  FilterChain() noexcept;

  /// Update rate [Hz] and cut-off [Hz] of filter[k], k = 1..6.
  static double update_rate_hz(int k) noexcept;
  static double cutoff_hz(int k) noexcept;
  /// Samples of the 8 kHz input between two updates of filter[k]: 4^(k-1).
  static std::uint32_t decimation(int k) noexcept;

  /// Feeds one 8 kHz sample of filter[0]. @return bit (k-1) set for each stage k that updated.
  std::uint32_t step(const Channels& filter0) noexcept;

  /// Latest output of filter[k], k = 1..6.
  [[nodiscard]] const Channels& output(int k) const noexcept { return stages_[k - 1].y1; }

  /// Subtracts `c` from every stage's state and output, as if its input had always been lower
  /// by `c` (the DSP does this when offsets change, so a tare takes effect at once instead of
  /// ringing through the cascade). Exact for a DC-gain-1 linear filter.
  void shift(const Channels& c) noexcept;
  /// Maps every stage's state and output through `m` (the DSP does this when the transform
  /// changes, so filtered data is re-expressed in the new frame at once). Exact: a constant
  /// linear map commutes with a linear filter.
  void transform(const Eigen::Matrix<double, 6, 6>& m) noexcept;
  /// Sets every stage to steady state at `value` (start-up).
  void reset(const Channels& value) noexcept;

  /// 8 kHz samples seen so far.
  [[nodiscard]] std::uint64_t samples() const noexcept { return samples_; }

 private:
  struct Stage {
    BiquadCoefficients c;
    Channels x1, x2, y1, y2;
  };
  static void update(Stage& s, const Channels& x) noexcept;
  std::array<Stage, kStages> stages_;
  std::uint64_t samples_ = 0;
};

}  // namespace rac::jr3
