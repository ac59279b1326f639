#pragma once
// The original cell's first encoder for ART-1: moment traces become 18-bit slope patterns.
//
// Input: steady readings per step (step, mx, my, mz [lb·in]). For each step and axis:
//  - slope: the change from the previous step (the first step uses the change to the next
//    one; a one-step trace is flat), as an angle on a plot where one step and
//    `moment_per_step` lb·in have equal length: angle = atan2(Δm / moment_per_step, Δstep).
//    |angle| < flat_deg is flat; otherwise positive or negative;
//  - side: the reading is above zero (> zero_band), below zero (< -zero_band), or within the
//    band (both halves).
// Output bits per step: for the above-zero half `Xp Xn X Yp Yn Y Zp Zn Z` (p positive slope,
// n negative, bare letter flat; X = mx, Y = my, Z = mz), then the same nine for below zero.
// Each axis sets exactly one slope bit in each half its reading lies in.
// Not real-time (allocates); pure functions.
#include <array>
#include <cstdint>
#include <vector>

#include "nnc/csv_reader.hpp"

namespace rac::nnc {

struct SlopeEncoderConfig {
  double flat_deg = 5.0;         ///< [deg] in [0, 90): below this |angle| is flat
  double moment_per_step = 1.0;  ///< [lb·in] drawn as long as one step; > 0
  double zero_band = 0.0;        ///< [lb·in] >= 0: readings within ±band count on both sides
};

/// @throw ParameterError naming the field.
void validate(const SlopeEncoderConfig& config);

struct TracePoint {
  double step = 0.0;
  std::array<double, 3> moment{};  ///< mx, my, mz [lb·in]
  std::size_t line = 0;
};

/// Rows `step,mx,my,mz` (an optional first row "step,mx,my,mz" is a header); steps must be
/// numbers that strictly increase. @throw CsvError naming file:line.
std::vector<TracePoint> parse_trace(const CsvTable& table);

using SlopeBits = std::array<std::uint8_t, 18>;

/// One 18-bit pattern per trace point (see the file comment).
std::vector<SlopeBits> encode_slopes(const std::vector<TracePoint>& trace,
                                     const SlopeEncoderConfig& config);

}  // namespace rac::nnc
