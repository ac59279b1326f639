#pragma once
// The drain thread (not real-time): every ~2 ms it empties the sampler's telemetry ring into
// the live view and the recorder, keeps the newest sample for the console's `wrench`, beats the
// watchdog's heartbeat while the sampler loop advances, and then runs the cell's own pass (its
// link events and safety trips into the event log).
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

#include "rt/cell/events/event_log.hpp"
#include "rt/cell/recording/recorder.hpp"
#include "rt/cell/sampler/wrench_sample.hpp"
#include "rt/core/spsc_channel.hpp"

namespace rac::cell {

class DrainThread {
 public:
  using Pass = std::function<void()>;
  DrainThread(rt::SpscChannel<WrenchSample>& telemetry, const EventLog& log, Recorder& recorder)
      : telemetry_(telemetry), log_(log), recorder_(recorder) {}
  DrainThread(const DrainThread&) = delete;
  DrainThread& operator=(const DrainThread&) = delete;
  ~DrainThread() { stop(); }

  /// Called on the drain thread whenever the sampler loop has advanced since the last pass
  /// (the systemd watchdog's keep-alive: it stops when the RT loop stalls). Before start().
  void set_heartbeat(std::function<void()> beat) { heartbeat_ = std::move(beat); }
  /// Starts the thread; `after_samples` runs on it after each pass over the ring.
  void start(Pass after_samples);
  /// Joins the thread. Idempotent.
  void stop();
  /// The newest sample taken from the ring (a copy under a lock). Any thread.
  [[nodiscard]] WrenchSample latest() const;

 private:
  void loop();
  void drain_samples();

  rt::SpscChannel<WrenchSample>& telemetry_;
  const EventLog& log_;  // its observer sees every sample
  Recorder& recorder_;
  std::function<void()> heartbeat_;
  Pass after_samples_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::uint64_t samples_ = 0;  // drain thread
  mutable std::mutex latest_mutex_;
  WrenchSample latest_{};
};

}  // namespace rac::cell
