#include "nnc/slope_encoder.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "nnc/errors.hpp"
#include "nnc/text_fields.hpp"

namespace rac::nnc {
namespace {

enum class Slope : std::uint8_t { kPositive = 0, kNegative = 1, kFlat = 2 };

Slope classify(double d_step, double d_moment, const SlopeEncoderConfig& c) {
  const double angle = std::atan2(d_moment / c.moment_per_step, d_step) * 180.0 / std::numbers::pi;
  if (std::abs(angle) < c.flat_deg) return Slope::kFlat;
  return angle > 0 ? Slope::kPositive : Slope::kNegative;
}

Slope slope_at(const std::vector<TracePoint>& trace, std::size_t i, std::size_t axis,
               const SlopeEncoderConfig& c) {
  if (trace.size() < 2) return Slope::kFlat;
  const std::size_t from = i == 0 ? 0 : i - 1;
  const std::size_t to = i == 0 ? 1 : i;
  return classify(trace[to].step - trace[from].step,
                  trace[to].moment[axis] - trace[from].moment[axis], c);
}

}  // namespace

void validate(const SlopeEncoderConfig& c) {
  if (!(c.flat_deg >= 0 && c.flat_deg < 90)) {
    throw ParameterError("flat angle must be in [0, 90) degrees, got " +
                         std::to_string(c.flat_deg));
  }
  if (!(std::isfinite(c.moment_per_step) && c.moment_per_step > 0)) {
    throw ParameterError("moment per step must be a finite value > 0, got " +
                         std::to_string(c.moment_per_step));
  }
  if (!(std::isfinite(c.zero_band) && c.zero_band >= 0)) {
    throw ParameterError("zero band must be a finite value >= 0, got " +
                         std::to_string(c.zero_band));
  }
}

std::vector<TracePoint> parse_trace(const CsvTable& t) {
  std::vector<TracePoint> trace;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const CsvRow& row = t.rows[r];
    if (r == 0 && row.fields == std::vector<std::string>{"step", "mx", "my", "mz"}) continue;
    if (row.fields.size() != 4) {
      throw CsvError(
          t.file, row.line,
          "row has " + std::to_string(row.fields.size()) + " fields, expected 4 (step,mx,my,mz)");
    }
    TracePoint p;
    p.line = row.line;
    for (std::size_t i = 0; i < 4; ++i) {
      const auto v = text::parse_double(row.fields[i]);
      if (!v) {
        throw CsvError(t.file, row.line,
                       std::string(i == 0 ? "step" : "moment") +
                           " is not a finite number: " + text::quote(row.fields[i]));
      }
      (i == 0 ? p.step : p.moment[i - 1]) = *v;
    }
    if (!trace.empty() && !(p.step > trace.back().step)) {
      throw CsvError(t.file, row.line,
                     "step " + row.fields[0] + " does not increase (previous row has " +
                         text::format_double(trace.back().step) + ")");
    }
    trace.push_back(p);
  }
  if (trace.empty()) throw CsvError(t.file, 0, "no data rows (only comments or empty lines)");
  return trace;
}

std::vector<SlopeBits> encode_slopes(const std::vector<TracePoint>& trace,
                                     const SlopeEncoderConfig& c) {
  validate(c);
  std::vector<SlopeBits> out(trace.size(), SlopeBits{});
  for (std::size_t i = 0; i < trace.size(); ++i) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const auto bit = axis * 3 + static_cast<std::size_t>(slope_at(trace, i, axis, c));
      const double reading = trace[i].moment[axis];
      if (reading >= -c.zero_band) out[i][bit] = 1;     // above zero, or within the band
      if (reading <= c.zero_band) out[i][9 + bit] = 1;  // below zero, or within the band
    }
  }
  return out;
}

}  // namespace rac::nnc
