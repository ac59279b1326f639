#pragma once
// Raw wrench samples from a CSV file, resampled to the DSP's 8 kHz: the input of
// `jr3sim --replay`. This comment is the one place the file format is defined.
//
// Format. Lines that are blank or start with '#' are skipped anywhere (a recording keeps its
// metadata and its trailer in them). The first other line is the header: comma-separated
// column names, each at most once, in any order:
//   t                     required: time [s], strictly increasing
//   fx fy fz mx my mz     required: the DSP's raw input, forces [lb], moments [lb·in]
//   seq                   optional: the sampler cycle number (unsigned, strictly increasing;
//                         a gap is samples the recorder dropped)
//   count1                optional: the DSP sample counter of the reading (0..65535)
//   flags                 optional: the sampler's flag bits (rt/cell/sampler/wrench_sample.hpp),
//                         hex with 0x or decimal
//   out_fx .. out_mz      optional, all six or none: what the sampler published (the filtered,
//                         host-compensated wrench [lb, lb·in]), kept to check a replay
// Any other column name is an error. Every row has one field per column.
//  - The original format, header `t,fx,fy,fz,mx,my,mz` (any rate), is this format with only
//    the required columns: such files read as they always did.
//  - A recording (rt/cell/recording/recording_file.hpp) writes
//    `seq,t,fx,fy,fz,mx,my,mz,count1,flags,out_fx,out_fy,out_fz,out_mx,out_my,out_mz`, every
//    number in its shortest round-trip form (std::to_chars), so each double reads back to the
//    same bits. Its fx..mz are the DSP's raw ADC words × default full scale / 16384, which are
//    exact binary fractions: feeding them back gives the DSP the very same words.
// Resampling: sample n (n = 0, 1, ...) is at t0 + n / 8000 s, up to the last row's time. A row
// on that grid (within 1e-6 of a sample) is returned as it is, bit for bit (an 8 kHz file
// comes back unchanged); a sample between rows is the linear interpolation of its neighbours.
// Errors name the file, the line, the field and the reason (CsvError).
// Loading allocates and throws (setup time); at() is RT safe.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/jr3/memory_map.hpp"

namespace rac::jr3 {

/// A bad CSV file: what() names the file, line, field and the reason.
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TimedWrench {
  double t = 0;  // [s]
  Wrench wrench = Wrench::Zero();
  // The optional columns (nullopt when the file has none).
  std::optional<std::uint64_t> seq{};
  std::optional<std::uint16_t> count1{};
  std::optional<std::uint32_t> flags{};
  std::optional<Wrench> out{};
};

/// Parses a whole file. @throw CsvError (missing file, bad header, bad number, time or seq not
/// increasing, no data row).
std::vector<TimedWrench> load_wrench_csv(const std::string& path);
/// Writes t and the six channels with the original header, full precision.
/// @throw CsvError when the file cannot be written.
void write_wrench_csv(const std::string& path, const std::vector<TimedWrench>& rows);
/// Appends `v` to `out` in its shortest round-trip decimal form (what the writers use).
void append_exact(std::string& out, double v);

class CsvReplay {
 public:
  /// @throw CsvError
  explicit CsvReplay(const std::string& path);
  explicit CsvReplay(std::vector<TimedWrench> rows);

  /// Number of 8 kHz samples the file covers.
  [[nodiscard]] std::size_t samples() const noexcept { return samples_; }
  /// Time of 8 kHz sample n [s].
  [[nodiscard]] double time_of(std::size_t n) const noexcept;
  /// The raw wrench of sample n: a row on the grid exactly, else interpolated (the last row's
  /// value beyond the end).
  [[nodiscard]] Wrench at(std::size_t n) const noexcept;

 private:
  std::vector<TimedWrench> rows_;
  std::vector<double> grid_;  // each row's position in samples, (t - t0) · 8000
  std::size_t samples_ = 0;
};

}  // namespace rac::jr3
