#pragma once
// One recording of the sampler's stream: a CSV file in the format `jr3sim --replay` reads
// (io/jr3/csv_replay.hpp defines it), one row per sampler cycle:
//   seq,t,fx,fy,fz,mx,my,mz,count1,flags,out_fx,out_fy,out_fz,out_mx,out_my,out_mz
//
// What is recorded, and why. The sampler's output `w` is the DSP's filter output after the
// host's bias; a filter's output depends on every input it ever had, so feeding a replay the
// filtered values would filter them a second time. The columns fx..mz are therefore the DSP's
// *input* of the reading: its raw ADC words (WrenchSample::raw) × default full scale / 16384,
// an exact binary fraction the DSP turns back into the very same words. With every DSP sample
// from power-up (the sampler at 8 kHz, one cycle per DSP sample, recorded from its first
// cycle) the replayed DSP repeats every filter state, and a Sampler with the same settings
// (the metadata lines) publishes the same `w` bit for bit; out_* keep the recorded `w` and
// `flags` to check it (replay_check.hpp).
//
// Layout: "# key=value" metadata lines (sampler settings, rate, clock, full scales, start
// time), the header, the rows, and a trailer
// "# end rows=N dropped=D ring_drops=R first_seq=A last_seq=B". `dropped` counts the cycles
// missing between the first and the last row (seq is the sampler's cycle number, so a gap is
// exactly the samples the ring could not hold); `ring_drops` is the ring's own count over the
// recording, which also holds any refused after the last row.
//
// Files: written as DIR/.NAME.part and renamed to DIR/NAME (rac-rec-YYYYMMDDTHHMMSSZ-PID-N.csv)
// by finish(), so a finished name is always a whole recording. A crash (or a kill) leaves the
// .part file: its metadata, the header and the rows up to the last buffered write (the buffer
// is written every drain pass, about every 2 ms), no trailer, and possibly a torn last line,
// which the reader rejects naming that line (delete it, and the rest replays).
//
// Thread rule: one thread at a time (the Recorder serialises the drain and the console). Not
// real-time: it formats text and writes a file.
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include "rt/cell/sampler/sampler_config.hpp"
#include "rt/cell/sampler/wrench_sample.hpp"

namespace rac::cell {

/// A recording that cannot be started, written or read: what() names the file and why.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a replay needs to rebuild the sampler that made the recording.
struct RecordingSetup {
  SamplerConfig sampler;
  double rate_hz = 8000;                       // sampler cycles per second
  std::string clock = "real";                  // real | sim
  std::array<double, 6> default_full_scale{};  // the DSP's raw ADC scale, fx..mz
};

/// Counts so far (or at the end).
struct RecordingCounts {
  std::uint64_t rows = 0;
  std::uint64_t dropped = 0;     // cycles missing between the first and the last row
  std::uint64_t ring_drops = 0;  // samples the full ring refused while recording (>= dropped:
                                 // it also counts those after the last row)
  std::optional<std::uint64_t> first_seq;
  std::uint64_t last_seq = 0;
};

class RecordingFile {
 public:
  /// Creates DIR (and parents) and DIR/.NAME.part and writes the metadata and the header.
  /// @throw RecordingError naming DIR and the system's reason when it cannot be written.
  RecordingFile(const std::filesystem::path& dir, const RecordingSetup& setup);
  RecordingFile(const RecordingFile&) = delete;
  RecordingFile& operator=(const RecordingFile&) = delete;
  /// A file never finished is closed and left as .part (what a crash leaves).
  ~RecordingFile();

  /// Appends one row (buffered). A seq gap since the last row counts as dropped samples.
  void append(const WrenchSample& s);
  /// Writes the buffered rows. @throw RecordingError on a write error (disk full).
  void flush();
  /// Writes the trailer (with the ring's drop count), closes and renames to the final name.
  /// @throw RecordingError
  std::filesystem::path finish(std::uint64_t ring_drops);

  [[nodiscard]] const RecordingCounts& counts() const noexcept { return counts_; }
  [[nodiscard]] const std::filesystem::path& final_path() const noexcept { return final_; }
  [[nodiscard]] const std::filesystem::path& part_path() const noexcept { return part_; }

 private:
  void write_metadata(const RecordingSetup& setup);
  RecordingSetup setup_;
  std::filesystem::path part_;
  std::filesystem::path final_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  RecordingCounts counts_;
};

/// A recording read back: its setup (from the metadata lines) and its trailer, if any.
struct RecordingInfo {
  RecordingSetup setup;
  std::map<std::string, std::string> meta;  // every key=value of the metadata lines
  std::optional<RecordingCounts> trailer;   // nullopt: the file was never finished
};
/// Reads the metadata and trailer lines of a recording. @throw RecordingError naming the file
/// and line when one is malformed or a setting is missing.
RecordingInfo read_recording_info(const std::filesystem::path& file);

}  // namespace rac::cell
