#pragma once
// rac::cell::Recorder: records the sampler's 8 kHz stream to a file, off the real-time path.
//
// The sampler pushes every WrenchSample into its telemetry ring (preallocated, lock-free,
// Sampler::telemetry()); the controller's drain thread pops them and hands each to record()
// here, which formats it into a RecordingFile (recording_file.hpp) while a recording is on.
// The sampler never waits for the file: when the drain (and so the writer) falls behind, the
// ring fills and the sampler's try_push drops the sample and counts it. A dropped sample is a
// gap in the recording's seq, counted in status(), in stop()'s summary and in the file's
// trailer. The ring holds 2 s at 8 kHz, so only a stall of the drain that long drops anything.
//
// Threads: start()/stop()/status() from any non-RT thread (the console, rac run); record()
// and pass_done() from the drain thread. A mutex serialises them; it is never taken by the
// sampler (or any RT thread). record() with no recording on costs one atomic load.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "rt/cell/recording/recording_file.hpp"
#include "rt/cell/sampler/wrench_sample.hpp"

namespace rac::cell {

/// How a recording ended.
struct RecordingSummary {
  std::filesystem::path file;
  RecordingCounts counts;
  std::string error;  // "" or the write error that ended it early
};

class Recorder {
 public:
  /// `setup` is asked at each start() (the DSP's full scales are read then); `ring_drops` gives
  /// the telemetry ring's drop count (any thread: SpscChannel::drops()).
  Recorder(std::function<RecordingSetup()> setup, std::function<std::uint64_t()> ring_drops)
      : setup_(std::move(setup)), ring_drops_(std::move(ring_drops)) {}
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;
  /// A recording still on is finished (renamed) here.
  ~Recorder();

  /// Starts a new recording in `dir`. @return the file it will be renamed to at stop().
  /// @throw RecordingError when one is already on, or `dir` cannot be created or written.
  std::filesystem::path start(const std::filesystem::path& dir);
  /// Ends the recording: trailer, close, rename. @throw RecordingError when none is on.
  RecordingSummary stop();
  [[nodiscard]] bool active() const noexcept { return active_.load(std::memory_order_acquire); }
  /// The sampler's rate of the present (or last) recording [Hz]: 8000 records every DSP sample.
  [[nodiscard]] double rate_hz() const {
    std::lock_guard lock(mutex_);
    return rate_hz_;
  }
  /// "recording=on file=... rows=N dropped=D ring_drops=R rate_hz=H" or
  /// "recording=off [last=FILE rows=N dropped=D ring_drops=R]".
  [[nodiscard]] std::string status() const;

  /// Drain thread: one sample popped from the telemetry ring.
  void record(const WrenchSample& sample) noexcept;
  /// Drain thread: the end of a pass over the ring (writes the buffered rows).
  void pass_done() noexcept;

 private:
  void fail(const std::string& what) noexcept;  // mutex held
  std::function<RecordingSetup()> setup_;
  std::function<std::uint64_t()> ring_drops_;
  std::uint64_t ring_drops_at_start_ = 0;  // guarded by mutex_
  mutable std::mutex mutex_;
  std::unique_ptr<RecordingFile> file_;  // guarded by mutex_
  double rate_hz_ = 0;
  std::optional<RecordingSummary> last_;
  std::string error_;  // a write error on the drain thread (ends the recording at stop())
  std::atomic<bool> active_{false};
};

}  // namespace rac::cell
