#pragma once
// Replays a recording (recording_file.hpp) through the pipeline that made it and compares:
// `jr3sim --replay FILE` (the simulated DSP, its own process, on POSIX shm) feeds a Sampler
// built from the recording's metadata, both paced one 8 kHz sample per tick by a lock-step
// SimClock this function masters (jr3sim steps, then the sampler reads, as in cellsim). Every
// cycle's raw DSP words, count1, flags and filtered wrench are compared with the recorded row;
// the wrench bit for bit.
//
// The host's own actions are replayed from the recorded flags, where they show exactly: a tare
// is the run of kTaring cycles (the bias is the mean of its last tare_samples cycles, so a
// request at the run's start — and again tare_samples before its end when the run is longer —
// gives the same bias and the same flags); a latch clear is a latched bit that disappears.
//
// An exact replay needs the DSP's whole history: the recording made at 8 kHz (one row per DSP
// sample), from the sampler's first cycle (seq 0, count1 1: the DSP's first sample), with no
// drop, and no DSP-side fault (a freeze or injected error is no input a replay can repeat).
// The comparison says which of these a recording misses (exact_not_expected) and still
// reports how far the replay agrees.
//
// Not real-time; blocks for the replay (about 10 µs of real time per sample).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace rac::cell {

struct ReplayComparison {
  std::uint64_t rows = 0;      // rows in the recording
  std::uint64_t replayed = 0;  // sampler cycles replayed
  std::uint64_t raw_equal = 0;
  std::uint64_t count1_equal = 0;
  std::uint64_t flags_equal = 0;
  std::uint64_t wrench_equal = 0;               // out_fx..out_mz identical, bit for bit
  double max_abs_diff = 0;                      // largest |Δw| over the replay [lb, lb·in]
  std::optional<std::uint64_t> first_mismatch;  // row index
  std::string first_mismatch_text;
  std::string exact_not_expected;  // "" when the recording allows an exact replay, else why not
  std::uint64_t tares = 0;         // tare requests replayed from the flags
  std::uint64_t clears = 0;        // latch clears replayed from the flags

  [[nodiscard]] bool exact() const noexcept {
    return rows != 0 && replayed == rows && raw_equal == rows && count1_equal == rows &&
           flags_equal == rows && wrench_equal == rows;
  }
};

/// @param jr3sim the jr3sim executable. @throw RecordingError (a file that is not a recording,
/// jr3sim that does not start or stops answering), jr3::CsvError (a bad row: file, line, field).
ReplayComparison replay_recording(const std::filesystem::path& file,
                                  const std::filesystem::path& jr3sim);
/// The comparison in a few lines for people ("replay: EXACT ..." or where it differs).
std::string describe(const ReplayComparison& c);

}  // namespace rac::cell
