#pragma once
// Raw wrench samples from a CSV file, resampled to the DSP's 8 kHz.
//
// File format: a header line `t,fx,fy,fz,mx,my,mz`, then one row per sample: t [s] strictly
// increasing, forces [lb], moments [lb·in]; any rate. Blank lines and lines starting with '#'
// are skipped. Resampling is linear interpolation at t0 + n / 8000 s, n = 0, 1, ... up to the
// last row's time (so an 8 kHz file comes back unchanged).
// Loading allocates and throws (setup time); next() is RT safe.
#include <cstddef>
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
};

/// Parses a whole file. @throw CsvError (missing file, bad header, bad number, time not
/// increasing, fewer than one row).
std::vector<TimedWrench> load_wrench_csv(const std::string& path);
/// Writes rows with the same header. @throw CsvError when the file cannot be written.
void write_wrench_csv(const std::string& path, const std::vector<TimedWrench>& rows);

class CsvReplay {
 public:
  /// @throw CsvError
  explicit CsvReplay(const std::string& path);
  explicit CsvReplay(std::vector<TimedWrench> rows);

  /// Number of 8 kHz samples the file covers.
  [[nodiscard]] std::size_t samples() const noexcept { return samples_; }
  /// Time of 8 kHz sample n [s].
  [[nodiscard]] double time_of(std::size_t n) const noexcept;
  /// The interpolated raw wrench of sample n (the last row's value beyond the end).
  [[nodiscard]] Wrench at(std::size_t n) const noexcept;

 private:
  std::vector<TimedWrench> rows_;
  std::size_t samples_ = 0;
};

}  // namespace rac::jr3
