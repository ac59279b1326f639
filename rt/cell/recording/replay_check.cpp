#include "rt/cell/recording/replay_check.hpp"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "io/jr3/csv_replay.hpp"
#include "io/jr3/mapping.hpp"
#include "rt/cell/recording/recording_file.hpp"
#include "rt/cell/sampler/sampler.hpp"
#include "rt/core/process/child_process.hpp"
#include "rt/core/shared_memory.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::cell {
namespace {
constexpr rt::Nanos kTick = rt::kNanosPerSecond / 8000;
constexpr std::uint32_t kLatches = sample_flag::kOverForceLimit | sample_flag::kSensorFault;

// jr3sim as a child process; stopped and reaped on the way out.
rt::ChildProcess start_child(const std::filesystem::path& program, std::vector<std::string> args) {
  args.insert(args.begin(), program.string());
  try {
    return rt::ChildProcess(std::move(args));
  } catch (const rt::ProcessError& e) {
    throw RecordingError(std::string("replay: ") + e.what());
  }
}

// Throws, naming what was awaited, when jr3sim has ended: a dead jr3sim is told from a slow one
// by its process, not by a timer (a loaded machine can take any time to start it).
void require_alive(rt::ChildProcess& child, const char* what) {
  if (const auto ended = child.try_wait()) {
    throw RecordingError("replay: jr3sim ended (" + ended->describe() + ") before it " +
                         std::string(what));
  }
}

// Polls until jr3sim has created its area and joined the clock, for as long as it lives (the
// test's own timeout bounds a jr3sim that hangs alive).
jr3::MappedArea open_when_ready(const std::string& name, const rt::SimClock& clock,
                                rt::ChildProcess& child) {
  for (;;) {
    try {
      jr3::MappedArea m = jr3::open_sim_area(name);
      if (m.area.load(jr3::offset::kModelNo) != 0 && clock.participants() == 1) return m;
    } catch (const rt::SharedMemoryError&) {
    }
    require_alive(child, "created its area and joined the clock");
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

// Registered is not yet waiting: jr3sim reads now() for its first deadline after it joins.
// An advance before that read would start it a tick late, one DSP sample behind every row
// (seen under stress-ng). Quiescent means it sleeps until the first tick.
void wait_until_waiting(rt::SimClock& clock, rt::ChildProcess& child, const char* what) {
  while (!clock.wait_until_quiescent(rt::kNanosPerSecond)) require_alive(child, what);
}

std::string hz(double rate) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", rate);
  return buf;
}

// Why a recording cannot replay exactly, or "" (see the header).
std::string exactness(const std::vector<jr3::TimedWrench>& rows, const RecordingInfo& info) {
  if (info.setup.rate_hz != 8000)
    return "recorded at " + hz(info.setup.rate_hz) +
           " Hz: the DSP samples between rows were not recorded (record at 8000 Hz: [sensor] "
           "sim_rate_hz = 8000 on the simulated clock)";
  if (*rows.front().seq != 0 || *rows.front().count1 != 1)
    return "the recording starts at sampler cycle " + std::to_string(*rows.front().seq) +
           " (DSP sample " + std::to_string(*rows.front().count1) +
           "), not at the first: the filters' history before it is unknown";
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (*rows[i].seq != *rows[i - 1].seq + 1)
      return "samples dropped after row " + std::to_string(i) + " (seq " +
             std::to_string(*rows[i - 1].seq) + " -> " + std::to_string(*rows[i].seq) + ")";
    if (*rows[i].count1 != static_cast<std::uint16_t>(*rows[i - 1].count1 + 1))
      return "the DSP did not advance by one sample per cycle at row " + std::to_string(i) +
             " (a stall, a freeze, or the real clock)";
  }
  return "";
}

// Rows before which the replay asks for a tare (see the header).
std::vector<bool> tare_starts(const std::vector<jr3::TimedWrench>& rows, int tare_samples) {
  std::vector<bool> at(rows.size(), false);
  const auto taring = [&](std::size_t i) { return (*rows[i].flags & sample_flag::kTaring) != 0; };
  const auto n = static_cast<std::size_t>(tare_samples);
  for (std::size_t a = 0; a < rows.size();) {
    if (!taring(a)) {
      ++a;
      continue;
    }
    std::size_t b = a;
    while (b + 1 < rows.size() && taring(b + 1)) ++b;
    std::size_t p = a;
    for (; p + n - 1 <= b; p += n) at[p] = true;
    if (p != b + 1 && b + 1 >= n) at[b + 1 - n] = true;  // restarted: the last n cycles count
    a = b + 1;
  }
  return at;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

struct RowCheck {
  bool raw, count1, flags, wrench;
  double diff;
};

RowCheck compare(const WrenchSample& s, const jr3::TimedWrench& row, const RecordingSetup& setup,
                 std::uint16_t count1_offset) {
  RowCheck c{true, true, *row.flags == s.flags, true, 0};
  c.count1 = static_cast<std::uint16_t>(*row.count1 - s.count1) == count1_offset;
  for (int i = 0; i < 6; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (jr3::units_to_counts(row.wrench[i], setup.default_full_scale[u]) != s.raw[u]) c.raw = false;
    if (!same_bits(s.w[u], (*row.out)[i])) c.wrench = false;
    c.diff = std::max(c.diff, std::abs(s.w[u] - (*row.out)[i]));
  }
  return c;
}

std::string mismatch_text(std::size_t i, const WrenchSample& s, const jr3::TimedWrench& row,
                          const RowCheck& c) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "row %zu (seq %llu): %s%s%s%sreplayed fz=%.17g flags=0x%x count1=%u, recorded "
                "fz=%.17g flags=0x%x count1=%u",
                i, static_cast<unsigned long long>(*row.seq), c.raw ? "" : "raw differs; ",
                c.count1 ? "" : "count1 differs; ", c.flags ? "" : "flags differ; ",
                c.wrench ? "" : "wrench differs; ", s.w[2], s.flags, s.count1, (*row.out)[2],
                *row.flags, *row.count1);
  return buf;
}

void require_recording_columns(const std::vector<jr3::TimedWrench>& rows,
                               const std::filesystem::path& file) {
  const auto& r = rows.front();
  if (!r.seq || !r.count1 || !r.flags || !r.out) {
    throw RecordingError(file.string() +
                         ": not a recording (needs the columns seq, count1, flags and "
                         "out_fx..out_mz: io/jr3/csv_replay.hpp)");
  }
}
}  // namespace

ReplayComparison replay_recording(const std::filesystem::path& file,
                                  const std::filesystem::path& jr3sim) {
  const RecordingInfo info = read_recording_info(file);
  const std::vector<jr3::TimedWrench> rows = jr3::load_wrench_csv(file.string());
  require_recording_columns(rows, file);
  ReplayComparison result;
  result.rows = rows.size();
  result.exact_not_expected = exactness(rows, info);
  const std::vector<bool> tares = tare_starts(rows, info.setup.sampler.tare_samples);
  const std::size_t samples = jr3::CsvReplay(rows).samples();
  // DSP samples per sampler cycle: 1 at 8 kHz; 8 for a 1 kHz recording (whose in-between DSP
  // inputs jr3sim interpolates, so that replay only approximates).
  const double ratio = 8000.0 / info.setup.rate_hz;
  const auto ticks_per_row = static_cast<int>(std::lround(ratio));
  if (ticks_per_row < 1 || std::abs(ratio - ticks_per_row) > 1e-9)
    throw RecordingError(file.string() + ": rate_hz " + hz(info.setup.rate_hz) +
                         " does not divide the DSP's 8000 Hz");

  rt::SimClock clock = rt::SimClock::create(rt::unique_shm_name("replay-clock"));
  const std::string shm = rt::unique_shm_name("replay-jr3");
  rt::ChildProcess child =
      start_child(jr3sim, {"--shm", shm, "--sim-clock", clock.name(), "--replay", file.string(),
                           "--samples", std::to_string(samples + 8)});  // + 8: the last row's ticks
  const jr3::MappedArea mapped = open_when_ready(shm, clock, child);
  wait_until_waiting(clock, child, "waited on the clock it joined");
  Sampler sampler(mapped.area, info.setup.sampler);
  std::optional<std::uint16_t> count1_offset;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    // A tick at a time the DSP steps at the new instant; then the sampler reads (as in cellsim).
    // The first row after one tick, then one every ticks_per_row: the sampler then reads each
    // row's own DSP sample (at 8 kHz every tick; below it the samples between are interpolated).
    for (int k = 0; k < (i == 0 ? 1 : ticks_per_row); ++k) {
      clock.advance_to(clock.now() + kTick);
      wait_until_waiting(clock, child, "stepped every row");
    }
    if (tares[i]) {
      sampler.request_tare();
      ++result.tares;
    }
    if (i > 0 && ((*rows[i - 1].flags & kLatches) & ~*rows[i].flags) != 0) {
      sampler.request_clear_latches();
      ++result.clears;
    }
    const WrenchSample& s = sampler.step(clock.now());
    if (!count1_offset) count1_offset = static_cast<std::uint16_t>(*rows[i].count1 - s.count1);
    const RowCheck c = compare(s, rows[i], info.setup, *count1_offset);
    ++result.replayed;
    result.raw_equal += c.raw ? 1 : 0;
    result.count1_equal += c.count1 ? 1 : 0;
    result.flags_equal += c.flags ? 1 : 0;
    result.wrench_equal += c.wrench ? 1 : 0;
    result.max_abs_diff = std::max(result.max_abs_diff, c.diff);
    if (!result.first_mismatch && !(c.raw && c.count1 && c.flags && c.wrench)) {
      result.first_mismatch = i;
      result.first_mismatch_text = mismatch_text(i, s, rows[i], c);
    }
  }
  clock.shut_down();
  (void)child.wait();
  return result;
}

std::string describe(const ReplayComparison& c) {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "replayed %llu of %llu rows through jr3sim --replay -> Sampler (%llu tares, "
      "%llu latch clears from the flags)\n"
      "identical: raw input %llu, count1 %llu, flags %llu, filtered wrench (bit for "
      "bit) %llu; max |dw| %.3g\n",
      static_cast<unsigned long long>(c.replayed), static_cast<unsigned long long>(c.rows),
      static_cast<unsigned long long>(c.tares), static_cast<unsigned long long>(c.clears),
      static_cast<unsigned long long>(c.raw_equal), static_cast<unsigned long long>(c.count1_equal),
      static_cast<unsigned long long>(c.flags_equal),
      static_cast<unsigned long long>(c.wrench_equal), c.max_abs_diff);
  std::string out = buf;
  if (c.first_mismatch) out += "first difference: " + c.first_mismatch_text + "\n";
  if (!c.exact_not_expected.empty())
    out += "not exact by construction: " + c.exact_not_expected + "\n";
  out += c.exact() ? "replay: EXACT" : "replay: DIFFERS";
  return out;
}

}  // namespace rac::cell
