#include "rt/cell/recording/recorder.hpp"

#include <cstdio>

namespace rac::cell {
namespace {
std::string counts_text(const RecordingCounts& c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "rows=%llu dropped=%llu ring_drops=%llu",
                static_cast<unsigned long long>(c.rows), static_cast<unsigned long long>(c.dropped),
                static_cast<unsigned long long>(c.ring_drops));
  return buf;
}
}  // namespace

Recorder::~Recorder() {
  if (!active()) return;
  try {
    (void)stop();
  } catch (const std::exception&) {
  }
}

std::filesystem::path Recorder::start(const std::filesystem::path& dir) {
  const RecordingSetup setup = setup_();
  // Held while the file is created (a few syscalls; the drain waits, the sampler never takes
  // it), so a refused second start leaves no empty .part behind.
  std::lock_guard lock(mutex_);
  if (file_) {
    throw RecordingError("already recording to " + file_->final_path().string() +
                         " ('record stop' first)");
  }
  file_ = std::make_unique<RecordingFile>(dir, setup);  // throws before anything changes
  const std::filesystem::path path = file_->final_path();
  rate_hz_ = setup.rate_hz;
  ring_drops_at_start_ = ring_drops_();
  error_.clear();
  active_.store(true, std::memory_order_release);
  return path;
}

RecordingSummary Recorder::stop() {
  std::unique_ptr<RecordingFile> file;
  RecordingSummary summary;
  {
    std::lock_guard lock(mutex_);
    if (!file_) throw RecordingError("not recording ('record start [DIR]' first)");
    active_.store(false, std::memory_order_release);
    file = std::move(file_);
    summary.error = error_;
  }
  const std::uint64_t ring_drops = ring_drops_() - ring_drops_at_start_;
  summary.counts = file->counts();
  summary.counts.ring_drops = ring_drops;
  summary.file = file->final_path();
  try {
    summary.file = file->finish(ring_drops);
  } catch (const RecordingError& e) {
    if (summary.error.empty()) summary.error = e.what();
    summary.file = file->part_path();
  }
  std::lock_guard lock(mutex_);
  last_ = summary;
  return summary;
}

std::string Recorder::status() const {
  std::lock_guard lock(mutex_);
  if (file_) {
    char rate[32];
    std::snprintf(rate, sizeof rate, " rate_hz=%g", rate_hz_);
    RecordingCounts c = file_->counts();
    c.ring_drops = ring_drops_() - ring_drops_at_start_;
    return "recording=on file=" + file_->final_path().string() + " " + counts_text(c) + rate +
           (error_.empty() ? "" : " error=" + error_);
  }
  if (!last_) return "recording=off";
  return "recording=off last=" + last_->file.string() + " " + counts_text(last_->counts) +
         (last_->error.empty() ? "" : " error=" + last_->error);
}

void Recorder::record(const WrenchSample& sample) noexcept {
  if (!active_.load(std::memory_order_acquire)) return;
  std::lock_guard lock(mutex_);
  if (!file_ || !error_.empty()) return;
  try {
    file_->append(sample);
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void Recorder::pass_done() noexcept {
  if (!active_.load(std::memory_order_acquire)) return;
  std::lock_guard lock(mutex_);
  if (!file_ || !error_.empty()) return;
  try {
    file_->flush();
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

void Recorder::fail(const std::string& what) noexcept {
  // A full disk: keep what was written, stop appending; stop() reports it.
  error_ = what;
}

}  // namespace rac::cell
