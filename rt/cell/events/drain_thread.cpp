#include "rt/cell/events/drain_thread.hpp"

#include <chrono>
#include <optional>
#include <utility>

namespace rac::cell {

void DrainThread::start(Pass after_samples) {
  after_samples_ = std::move(after_samples);
  stop_.store(false);
  thread_ = std::thread([this] { loop(); });
}

void DrainThread::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

WrenchSample DrainThread::latest() const {
  std::lock_guard lock(latest_mutex_);
  return latest_;
}

void DrainThread::drain_samples() {
  const std::uint64_t drained_before = samples_;
  std::optional<WrenchSample> newest;
  while (const auto sample = telemetry_.try_pop()) {
    ++samples_;
    if (auto* o = log_.observer()) o->on_sample(*sample);
    recorder_.record(*sample);
    newest = *sample;
  }
  if (newest) {
    std::lock_guard lock(latest_mutex_);
    latest_ = *newest;
  }
  recorder_.pass_done();
  if (heartbeat_ && samples_ != drained_before) heartbeat_();
}

void DrainThread::loop() {
  while (!stop_.load(std::memory_order_acquire)) {
    drain_samples();
    if (after_samples_) after_samples_();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // not RT: plain sleep
  }
}

}  // namespace rac::cell
