// `rac compare A.json B.json [--plots DIR]` end to end on two hand-written reports of one
// campaign, whose figures are small enough to check by hand.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "tests/support/program_run.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using rac::test::ProgramRun;

ProgramRun run_rac(const std::string& args) {
  return rac::test::run_program("rac", args, rac::test::Stderr::kMergedIntoOut);
}

std::string insertion(int index, const char* learning, const char* result, int align, int expl,
                      int total, double mean_f, double max_f, int kb) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                R"({"index": %d, "parts": "circular-chamfered", "offset": [-2.5, -2.5, 0.0],
                    "learning": "%s", "new_patterns": 0, "learnt_motions": [],
                    "alignment_motions": %d, "exploration_motions": %d, "total_motions": %d,
                    "processing_time_s": 0.1, "insertion_time_s": 3.0, "result": "%s",
                    "max_force_lb": %.2f, "mean_force_lb": %.2f, "depth_mm": 12.0, "kb_size": %d})",
                index, learning, align, expl, total, result, max_f, mean_f, kb);
  return buf;
}

// A: the original's rules; B: the rac profile. Insertions 1-2 learn at (-2.5, -2.5), 3 does not.
const std::string kReportA =
    R"({"campaign": "circular-chamfered", "clock": "sim", "profile": "original",
  "insertions": [)" +
    insertion(1, "ON", "ok", 10, 0, 40, 3.0, 6.0, 13) + "," +
    insertion(2, "ON", "timeout", 30, 0, 80, 5.0, 12.0, 15) + "," +
    insertion(3, "OFF", "ok", 20, 0, 50, 4.0, 8.0, 15) + "]}";
const std::string kReportB = R"({"campaign": "circular-chamfered", "clock": "sim", "profile": "rac",
  "insertions": [)" + insertion(1, "ON", "ok", 5, 4, 30, 2.0, 4.0, 13) +
                             "," + insertion(2, "ON", "ok", 5, 2, 35, 2.5, 5.0, 14) + "," +
                             insertion(3, "OFF", "ok", 10, 6, 40, 2.0, 4.0, 14) + "]}";

class CompareEndToEnd : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const auto file = dir_ / name;
    std::ofstream(file) << text;
    return file.string();
  }
  rac::test::TempDir dir_;
};

TEST_F(CompareEndToEnd, UnitsSiShowsTheForcesInNewtons) {
  const auto a = write("a.json", kReportA);
  const auto b = write("b.json", kReportB);
  const ProgramRun si = run_rac("compare " + a + " " + b + " --units si");
  ASSERT_EQ(si.exit_code, 0) << si.out;
  EXPECT_NE(si.out.find("3 insertions, forces in N"), std::string::npos) << si.out;
  // Insertion 2: A's 12 lb and B's 5 lb peaks, as 53.38 N and 22.24 N.
  EXPECT_NE(
      si.out.find("timeout         30    0    80  53.38 | ok               5    2    35  22.24"),
      std::string::npos)
      << si.out;
  const ProgramRun lb = run_rac("compare " + a + " " + b);
  EXPECT_NE(lb.out.find("3 insertions, forces in lb"), std::string::npos) << lb.out;
  EXPECT_EQ(run_rac("compare " + a + " " + b + " --units kN").exit_code, 2);
}

TEST_F(CompareEndToEnd, PrintsBothProfilesPerInsertionAndPerGroupWithTheirRatios) {
  const auto a = write("a.json", kReportA);
  const auto b = write("b.json", kReportB);
  const ProgramRun r = run_rac("compare " + a + " " + b);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto& out = r.out;
  EXPECT_NE(out.find("compare campaign circular-chamfered, 3 insertions"), std::string::npos)
      << out;
  EXPECT_NE(out.find("A: profile original (" + a), std::string::npos) << out;
  EXPECT_NE(out.find("B: profile rac (" + b), std::string::npos) << out;
  // Per insertion: A timed out where B succeeded.
  EXPECT_NE(out.find("timeout         30    0    80  12.00 | ok               5    2    35   5.00"),
            std::string::npos)
      << out;
  // Per group: (-2.5, -2.5) ON is insertions 1-2: A 1/2 ok, alignment (10+30)/2 = 20,
  // total 60, mean force 4, max 12; B 2/2 ok, 5, exploration 3, total 32.5, 2.25, 5.
  // B/A: 5/20 = 0.25, exploration has no ratio (A's is 0), 32.5/60 = 0.54, 2.25/4 = 0.56,
  // 5/12 = 0.42.
  EXPECT_NE(out.find("(-2.50, -2.50, 0.00) ON"), std::string::npos) << out;
  EXPECT_NE(out.find("  1/2     20.0   0.0   60.0   4.00  12.00 |   2/2      5.0   3.0   32.5   "
                     "2.25   5.00 |       0.25     -  0.54  0.56  0.42"),
            std::string::npos)
      << out;
  // The OFF group (insertion 3) and every insertion together: B/A 10/20, 40/50, 2/4, 4/8;
  // overall (20+... ) alignment 20 vs 6.67 = 0.33, total 56.67 vs 35 = 0.62, force 4 vs 2.17
  // = 0.54, max 12 vs 5 = 0.42.
  EXPECT_NE(out.find("(-2.50, -2.50, 0.00) OFF"), std::string::npos) << out;
  EXPECT_NE(out.find("0.50     -  0.80  0.50  0.50"), std::string::npos) << out;
  EXPECT_NE(out.find("all "), std::string::npos) << out;
  EXPECT_NE(out.find("  2/3     20.0   0.0   56.7   4.00  12.00 |   3/3      6.7   4.0   35.0   "
                     "2.17   5.00 |       0.33     -  0.62  0.54  0.42"),
            std::string::npos)
      << out;
}

TEST_F(CompareEndToEnd, WritesOnePlotWithBothProfiles) {
  if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "no gnuplot";
  const ProgramRun r = run_rac("compare " + write("a.json", kReportA) + " " +
                               write("b.json", kReportB) + " --plots " + (dir_ / "plots").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto png = dir_ / "plots" / "comparison.png";
  EXPECT_NE(r.out.find("plot: " + png.string()), std::string::npos) << r.out;
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  std::ifstream gp(dir_ / "plots" / "comparison.gp");
  const std::string script((std::istreambuf_iterator<char>(gp)), {});
  EXPECT_NE(script.find("t 'original ok'"), std::string::npos) << script;
  EXPECT_NE(script.find("t 'rac ok'"), std::string::npos) << script;
  EXPECT_NE(script.find("knowledge base size"), std::string::npos) << script;
  EXPECT_NE(script.find("set object 1 rect from 2.5"), std::string::npos) << script;  // OFF shaded
}

TEST_F(CompareEndToEnd, BadFilesAreNamedWithTheirProblemAndExit2) {
  const auto a = write("a.json", kReportA);
  const auto missing = (dir_ / "missing.json").string();
  ProgramRun r = run_rac("compare " + a + " " + missing);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("rac compare: " + missing + ": cannot open"), std::string::npos) << r.out;

  const auto garbage = write("garbage.json", "{\"campaign\": ");
  r = run_rac("compare " + garbage + " " + a);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find(garbage + ": not JSON"), std::string::npos) << r.out;

  std::string no_result = kReportB;
  no_result.replace(no_result.find("\"result\": \"ok\""), 14, "\"outcome\": \"ok\"");
  const auto bad_key = write("no-result.json", no_result);
  r = run_rac("compare " + a + " " + bad_key);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find(bad_key + ": insertions[1].result: missing"), std::string::npos) << r.out;

  std::string other = kReportB;
  other.replace(other.find("circular-chamfered"), 18, "square-chamfered");
  const auto other_file = write("other.json", other);
  r = run_rac("compare " + a + " " + other_file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find(other_file + ": campaign 'square-chamfered' is not " + a +
                       "'s campaign 'circular-chamfered'"),
            std::string::npos)
      << r.out;

  std::string moved = kReportB;
  moved.replace(moved.rfind("[-2.5, -2.5, 0.0]"), 17, "[1.0, -2.5, 0.0]");
  const auto moved_file = write("moved.json", moved);
  r = run_rac("compare " + a + " " + moved_file);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find(moved_file + ": insertion 3 was run under other conditions"),
            std::string::npos)
      << r.out;
}

}  // namespace
