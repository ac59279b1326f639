// The recorder off the real-time path: the sampler pushes into its preallocated telemetry ring
// and nothing else; with the consumer stalled it still runs every cycle, allocates nothing, and
// the samples the full ring refused are dropped, counted, and show in the recording as a seq gap
// (status, stop's summary and the trailer agree).
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <thread>
#include <vector>

#include "io/jr3/csv_replay.hpp"
#include "io/jr3/dsp_emulator.hpp"
#include "rt/cell/recording/recorder.hpp"
#include "rt/cell/sampler/sampler.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using namespace rac::cell;
using rac::jr3::DataArea;

constexpr std::size_t kRing = 256;

struct Bench {
  explicit Bench(SamplerConfig c)
      : dsp(DataArea(words.data())), sampler(DataArea(words.data()), c) {}
  static SamplerConfig config() {
    SamplerConfig c;
    c.telemetry_capacity = kRing;
    return c;
  }
  // One DSP sample, then one sampler cycle (as in lock-step). @return allocations by step().
  std::uint64_t cycle(int n) {
    dsp.step(rac::jr3::Wrench::Constant(0.01 * (n % 50)));
    const rac::test::AllocationScope scope;
    (void)sampler.step(static_cast<rac::rt::Nanos>(n + 1) * 125'000);
    return scope.count();
  }
  std::vector<std::uint32_t> words = std::vector<std::uint32_t>(rac::jr3::kDataAreaWords);
  rac::jr3::DspEmulator dsp;
  Sampler sampler;
};

RecordingSetup setup_of(const Sampler& s) {
  RecordingSetup r;
  r.sampler = s.config();
  r.default_full_scale = {25, 25, 50, 50, 50, 50};
  return r;
}

// Pops what the ring holds into the recorder, as the drain thread does. @return samples popped.
std::uint64_t drain(Sampler& s, Recorder& rec) {
  std::uint64_t n = 0;
  while (const auto sample = s.telemetry().try_pop()) {
    rec.record(*sample);
    ++n;
  }
  rec.pass_done();
  return n;
}

TEST(RecorderSampler, AStalledWriterNeverStopsTheSamplerWhichAllocatesNothingAndCountsDrops) {
  rac::test::TempDir dir;
  Bench b(Bench::config());
  Recorder rec([&] { return setup_of(b.sampler); }, [&] { return b.sampler.telemetry().drops(); });
  (void)rec.start(dir / "rec");
  for (int n = 0; n < 10; ++n) (void)b.cycle(n);  // warm-up (first-cycle paths)
  EXPECT_EQ(drain(b.sampler, rec), 10u);

  // The writer stalls (nobody drains) for 8 ring-fulls of cycles: every cycle still runs.
  std::uint64_t allocations = 0;
  const int stalled = 8 * static_cast<int>(kRing);
  for (int n = 10; n < 10 + stalled; ++n) allocations += b.cycle(n);
  EXPECT_EQ(allocations, 0u) << "the sampler allocated while recording";
  EXPECT_EQ(b.sampler.cycles(), static_cast<std::uint64_t>(10 + stalled));
  const std::uint64_t ring_drops = b.sampler.telemetry().drops();
  EXPECT_GT(ring_drops, 0u);

  const std::uint64_t kept = drain(b.sampler, rec);
  EXPECT_EQ(kept + ring_drops, static_cast<std::uint64_t>(stalled));
  for (int n = 10 + stalled; n < 20 + stalled; ++n) (void)b.cycle(n);  // the writer is back
  EXPECT_EQ(drain(b.sampler, rec), 10u);
  EXPECT_NE(rec.status().find("dropped=" + std::to_string(ring_drops)), std::string::npos)
      << rec.status();

  const RecordingSummary summary = rec.stop();
  EXPECT_EQ(summary.counts.dropped, ring_drops);  // every drop is a gap between two rows here
  EXPECT_EQ(summary.counts.ring_drops, ring_drops);
  EXPECT_EQ(summary.counts.rows, 10 + kept + 10);
  const auto info = read_recording_info(summary.file);
  ASSERT_TRUE(info.trailer.has_value());
  EXPECT_EQ(info.trailer->dropped, ring_drops);
  EXPECT_EQ(info.trailer->ring_drops, ring_drops);
  EXPECT_EQ(rac::jr3::load_wrench_csv(summary.file.string()).size(), summary.counts.rows);
  EXPECT_NE(rec.status().find("recording=off last="), std::string::npos);
}

TEST(RecorderSampler, TheSamplerThreadRunsFreelyWhileTheDrainThreadWritesTheFile) {
  // Two threads as in the controller: the sampler thread never touches the recorder, the
  // drain thread writes; the sampler's cycles allocate nothing while the file is written.
  rac::test::TempDir dir;
  Bench b(Bench::config());
  Recorder rec([&] { return setup_of(b.sampler); }, [&] { return b.sampler.telemetry().drops(); });
  (void)rec.start(dir / "rec");
  std::atomic<bool> done{false};
  std::thread drainer([&] {
    while (!done.load()) {
      (void)drain(b.sampler, rec);
      std::this_thread::yield();
    }
    (void)drain(b.sampler, rec);
  });
  std::uint64_t allocations = 0;
  for (int n = 0; n < 20000; ++n) allocations += b.cycle(n);
  done.store(true);
  drainer.join();
  EXPECT_EQ(allocations, 0u);
  const RecordingSummary s = rec.stop();
  // Every cycle is either a row or a counted drop (some after the last row: not a gap).
  EXPECT_EQ(s.counts.rows + s.counts.ring_drops, 20000u);
  EXPECT_EQ(s.counts.ring_drops, b.sampler.telemetry().drops());
  EXPECT_LE(s.counts.dropped, s.counts.ring_drops);
}

TEST(RecorderSampler, StartAndStopRefuseWhatCannotBeDone) {
  rac::test::TempDir dir;
  Bench b(Bench::config());
  Recorder rec([&] { return setup_of(b.sampler); }, [&] { return b.sampler.telemetry().drops(); });
  EXPECT_THROW((void)rec.stop(), RecordingError);
  (void)rec.start(dir / "rec");
  EXPECT_THROW((void)rec.start(dir / "rec"), RecordingError);
  (void)rec.stop();
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "rec")) {
    EXPECT_EQ(e.path().extension(), ".csv") << "the refused start left " << e.path();
    ++files;
  }
  EXPECT_EQ(files, 1);
  std::ofstream(dir / "file") << "x";
  try {
    (void)rec.start(dir / "file");
    FAIL() << "a regular file was accepted as the recording directory";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "file").string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(rec.active());
}

}  // namespace
