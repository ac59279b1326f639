// The replay file format (io/jr3/csv_replay.hpp) and one recording's file
// (rt/cell/recording/recording_file.hpp): old files still read, a recording reads back to the
// same bits, bad input names its line and field, files appear whole or as .part.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "io/jr3/csv_replay.hpp"
#include "io/jr3/data_area.hpp"
#include "rt/cell/recording/recording_file.hpp"
#include "tests/support/temp_dir.hpp"

namespace {
using rac::jr3::CsvError;
using rac::jr3::load_wrench_csv;
using namespace rac::cell;

std::string write(const rac::test::TempDir& dir, const std::string& name, const std::string& text) {
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    (void)load_wrench_csv(path);
  } catch (const CsvError& e) {
    return e.what();
  }
  return "no error";
}

RecordingSetup setup() {
  RecordingSetup s;
  s.rate_hz = 8000;
  s.clock = "sim";
  s.default_full_scale = {25, 25, 50, 50, 50, 50};
  s.sampler.gravity << 0.1, 0, -0.25, 0, 0, 1.0 / 3.0;
  return s;
}

WrenchSample sample(std::uint64_t seq) {
  WrenchSample s;
  s.seq = seq;
  s.t = static_cast<rac::rt::Nanos>(seq + 1) * 125'000;
  s.count1 = static_cast<std::uint16_t>(seq + 1);
  s.raw = {static_cast<std::int16_t>(seq), -7, 16384, -32768, 32767, 3};
  s.w = {0.1 + static_cast<double>(seq), 1.0 / 3.0, -2.0 / 7.0, 1e-17, -123.456789012345678,
         std::nextafter(1.0, 2.0)};
  s.flags = 0x80 | (seq % 2 == 0 ? 0x100u : 0u);
  return s;
}

TEST(ReplayFormat, TheOriginalSevenColumnFileStillReadsAsBefore) {
  rac::test::TempDir dir;
  const auto path = write(dir, "old.csv",
                          "# a comment\nt,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n"
                          "0.001, 2,2,3,4,5,6\n");
  const auto rows = load_wrench_csv(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FALSE(rows[0].seq.has_value());
  EXPECT_FALSE(rows[0].out.has_value());
  const rac::jr3::CsvReplay replay(rows);
  EXPECT_EQ(replay.samples(), 9u);         // 1 ms at 8 kHz, both ends
  EXPECT_DOUBLE_EQ(replay.at(4)[0], 1.5);  // interpolated half-way
  EXPECT_EQ(replay.at(8)[0], 2.0);
}

TEST(ReplayFormat, RowsOnTheEightKilohertzGridComeBackBitForBit) {
  // Times as a recording writes them (to the ns): t0 + n/8000 in floating point is not the
  // row's t, yet the row itself must come back, not an interpolation 1e-12 beside it.
  rac::test::TempDir dir;
  std::string text = "t,fx,fy,fz,mx,my,mz\n";
  std::vector<double> fx;
  for (int n = 0; n < 200; ++n) {
    char t[32];
    std::snprintf(t, sizeof t, "%.9f", (n + 1) * 125e-6 + 12.345);
    fx.push_back(std::ldexp(25.0 * (n * 37 % 1000 - 500), -14));
    std::string v;
    rac::jr3::append_exact(v, fx.back());
    text += std::string(t) + "," + v + ",0,0,0,0,0\n";
  }
  const rac::jr3::CsvReplay replay(load_wrench_csv(write(dir, "grid.csv", text)));
  ASSERT_EQ(replay.samples(), 200u);
  for (std::size_t n = 0; n < 200; ++n) EXPECT_EQ(replay.at(n)[0], fx[n]) << n;
}

TEST(ReplayFormat, BadInputNamesTheLineAndTheField) {
  rac::test::TempDir dir;
  const std::string h = "seq,t,fx,fy,fz,mx,my,mz,count1,flags\n";
  EXPECT_NE(error_of(write(dir, "a.csv", h + "0,0,1,2,3,4,5,6,1,0x1\n1,0.1,1,2,3,4,5,6,70000,0\n"))
                .find("a.csv:3: field 'count1' is not a whole number 0..65535: '70000'"),
            std::string::npos)
      << error_of((dir / "a.csv").string());
  EXPECT_NE(
      error_of(write(dir, "b.csv", h + "0,0,1,2,3,4,5,6,1,0xZZ\n")).find("b.csv:2: field 'flags'"),
      std::string::npos);
  EXPECT_NE(error_of(write(dir, "c.csv", h + "5,0,1,2,3,4,5,6,1,0\n5,1,1,2,3,4,5,6,2,0\n"))
                .find("c.csv:3: field 'seq' must increase"),
            std::string::npos);
  EXPECT_NE(error_of(write(dir, "d.csv", "t,fx,fy,fz,mx,my,mz,speed\n0,1,2,3,4,5,6,7\n"))
                .find("d.csv:1: header: unknown column 'speed'"),
            std::string::npos);
  EXPECT_NE(error_of(write(dir, "e.csv", "t,fx,fy,fz,mx,my\n0,1,2,3,4,5\n"))
                .find("column 'mz' is missing"),
            std::string::npos);
  EXPECT_NE(
      error_of(write(dir, "f.csv", h + "0,0,1,2,3,4,5\n")).find("f.csv:2: expected 10 fields"),
      std::string::npos);
  EXPECT_NE(error_of(write(dir, "g.csv", "t,fx,fy,fz,mx,my,mz,out_fx\n0,1,2,3,4,5,6,7\n"))
                .find("all six or none"),
            std::string::npos);
  EXPECT_NE(
      error_of(write(dir, "h.csv", h + "0,0,1,2,nan,4,5,6,1,0\n")).find("h.csv:2: field 'fz'"),
      std::string::npos);
}

TEST(RecordingFile, ARecordingReadsBackToTheSameBitsWithItsSetupAndTrailer) {
  rac::test::TempDir dir;
  RecordingFile file(dir / "rec", setup());
  EXPECT_TRUE(std::filesystem::exists(file.part_path()));
  EXPECT_FALSE(std::filesystem::exists(file.final_path()));
  for (std::uint64_t seq : {0, 1, 2, 5, 6}) file.append(sample(seq));  // 3 and 4 dropped
  const auto path = file.finish(2);
  EXPECT_FALSE(std::filesystem::exists(file.part_path()));
  ASSERT_TRUE(std::filesystem::exists(path));

  const auto rows = load_wrench_csv(path.string());
  ASSERT_EQ(rows.size(), 5u);
  const std::uint64_t seqs[] = {0, 1, 2, 5, 6};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const WrenchSample s = sample(seqs[i]);
    EXPECT_EQ(*rows[i].seq, s.seq);
    EXPECT_EQ(*rows[i].count1, s.count1);
    EXPECT_EQ(*rows[i].flags, s.flags);
    EXPECT_EQ(rows[i].t, rac::rt::to_seconds(s.t));
    for (int k = 0; k < 6; ++k) {
      const auto u = static_cast<std::size_t>(k);
      EXPECT_EQ((*rows[i].out)[k], s.w[u]) << "row " << i << " out " << k;  // exact
      EXPECT_EQ(rac::jr3::units_to_counts(rows[i].wrench[k], setup().default_full_scale[u]),
                s.raw[u]);
    }
  }
  const RecordingInfo info = read_recording_info(path);
  ASSERT_TRUE(info.trailer.has_value());
  EXPECT_EQ(info.trailer->rows, 5u);
  EXPECT_EQ(info.trailer->dropped, 2u);
  EXPECT_EQ(info.trailer->ring_drops, 2u);
  EXPECT_EQ(info.trailer->last_seq, 6u);
  EXPECT_EQ(info.setup.rate_hz, 8000);
  EXPECT_EQ(info.setup.clock, "sim");
  EXPECT_EQ(info.setup.sampler.gravity, setup().sampler.gravity);  // bit for bit
  EXPECT_EQ(info.setup.default_full_scale, setup().default_full_scale);
  EXPECT_FALSE(info.setup.sampler.sensor_to_tool.has_value());
}

TEST(RecordingFile, AnUnfinishedRecordingIsLeftAsPartWithItsRowsAndNoTrailer) {
  rac::test::TempDir dir;
  std::filesystem::path part;
  {
    RecordingFile file(dir / "rec", setup());
    part = file.part_path();
    for (std::uint64_t seq = 0; seq < 100; ++seq) file.append(sample(seq));
  }  // destroyed without finish(): what a stop that never came leaves
  ASSERT_TRUE(std::filesystem::exists(part));
  EXPECT_EQ(load_wrench_csv(part.string()).size(), 100u);
  EXPECT_FALSE(read_recording_info(part).trailer.has_value());
}

TEST(RecordingFile, ADirectoryThatCannotBeWrittenIsRefusedWithTheReason) {
  // A path under a regular file fails for every user (root writes through permission bits).
  rac::test::TempDir dir;
  std::ofstream(dir / "plain") << "x";
  try {
    RecordingFile file(dir / "plain" / "rec", setup());
    FAIL() << "a directory under a regular file was accepted";
  } catch (const RecordingError& e) {
    EXPECT_NE(std::string(e.what()).find("recording directory " + (dir / "plain" / "rec").string()),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
