// rac-nnc run as a real process: outputs on hand-checked inputs, exit status 2 and one
// "rac-nnc: FILE:LINE: reason" line on malformed input.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include "tests/support/temp_dir.hpp"

namespace {

struct ToolRun {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class NncTool : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  ToolRun run(const std::string& args) { return run_prefixed("", args); }
  // run() under `timeout 60`: a tool that hangs exits 124.
  ToolRun run_bounded(const std::string& args) { return run_prefixed("timeout 60 ", args); }
  rac::test::TempDir dir_;

 private:
  ToolRun run_prefixed(const std::string& prefix, const std::string& args) {
    const auto out = dir_ / "stdout";
    const auto err = dir_ / "stderr";
    const std::string cmd = prefix + (rac::test::bin_dir() / "rac-nnc").string() + " " + args +
                            " >" + out.string() + " 2>" + err.string();
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
  }
};

TEST_F(NncTool, Art1PrintsEveryPresentationAndTheCategoryCount) {
  const auto f = write("a.csv", "# three patterns\n1,1,0,0\n\n1,1,1,0\n0,1,1,0\n");
  const ToolRun r = run("art1 --rho 0.7 --L 2 --epochs 2 " + f.string());
  EXPECT_EQ(r.status, 0) << r.err;
  // Worked by hand in test_art1.cpp's terms: in epoch 2, 1110 ties nodes 1 and 2 (T = 4/3),
  // fails both at 2/3 < 0.7 and commits node 3.
  EXPECT_EQ(r.out,
            "epoch,row,category,new\n1,1,1,1\n1,2,2,1\n1,3,2,0\n2,1,1,0\n2,2,3,1\n2,3,2,0\n"
            "categories=3\n");
}

TEST_F(NncTool, FamPrintsCategoriesPredictionsAndAccuracy) {
  const auto train = write("train.csv", "# a,label\n0.2,A\n0.4,B\n");
  const auto test = write("test.csv", "0.3,A\n0.35,B\n0.9,B\n");
  ToolRun r = run("fam --train " + train.string() + " --test " + test.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out,
            "categories_a=2\ncategories_b=2\nrow,predicted,category_a\n1,A,1\n2,B,2\n3,B,2\n"
            "accuracy=1\n");
  r =
      run("fam --rho-a 1.0 --rho-ab 0 --rho-b 1 --epsilon 0 --beta 1 --alpha 0.5 --epochs 1 "
          "--train " +
          train.string() + " --test " + test.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("1,none,0\n2,none,0\n3,none,0\naccuracy=0\n"), std::string::npos) << r.out;
}

TEST_F(NncTool, MalformedInputExitsWithStatusTwoAndOneLine) {
  const auto train = write("train.csv", "0.2,A\n\n1.5,B\n");
  const auto test = write("test.csv", "0.3,A\n");
  ToolRun r = run("fam --train " + train.string() + " --test " + test.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "rac-nnc: " + train.string() + ":3: field 1 is 1.5, outside [0, 1]\n");
  const auto wide = write("wide.csv", "0.3,0.4,A\n");
  r = run("fam --train " + test.string() + " --test " + wide.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "rac-nnc: " + wide.string() +
                       ":1: row has 3 fields, expected 2 (1 inputs and a label)\n");
  r = run("art1 --rho 0.5 " + write("b.csv", "1,0\n0,x\n").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("b.csv:2: field 2 is 'x', expected 0 or 1"), std::string::npos) << r.err;
  r = run("art1 --rho 0.5 " + (dir_ / "missing.csv").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("missing.csv:0: cannot open"), std::string::npos) << r.err;
}

TEST_F(NncTool, ParametersOutsideTheirRangeExitWithStatusTwo) {
  const auto f = write("a.csv", "1,0\n");
  ToolRun r = run("art1 --rho 1.5 " + f.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("rho must be in [0, 1]"), std::string::npos) << r.err;
  r = run("art1 --rho 0.5 --L 1 " + f.string());
  EXPECT_EQ(r.status, 2);
  r = run("art1 --rho abc " + f.string());
  EXPECT_EQ(r.status, 2);
  r = run("fam --train " + f.string());  // --test missing
  EXPECT_EQ(r.status, 2);
}

TEST_F(NncTool, KbDeriveCheckShowAndCompare) {
  const auto kb = dir_ / "pkb.csv";
  ToolRun r = run("kb derive chamferless " + kb.string());
  ASSERT_EQ(r.status, 0) << r.err;
  r = run("kb check " + kb.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "ok: " + kb.string() + ": 16 pairs (16 pkb, 0 learnt)\n");
  r = run("kb show " + kb.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("16 categories after a full retrain"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("   2    0.000    0.000    7.500    0.000    0.000    0.000  Z+     pkb"),
            std::string::npos)
      << r.out;
  r = run("kb compare " + kb.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("categories_full=16\ncategories_incremental=16\n"), std::string::npos);
}

TEST_F(NncTool, KbCheckNamesTheBrokenLine) {
  const auto kb = dir_ / "pkb.csv";
  ASSERT_EQ(run("kb derive chamfered " + kb.string()).status, 0);
  std::string text = slurp(kb);
  text.replace(text.find(",Z+,pkb"), 7, ",Z*,pkb");
  std::ofstream(kb) << text;
  const ToolRun r = run("kb check " + kb.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("rac-nnc: " + kb.string() + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown motion 'Z*'"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST_F(NncTool, SlopesPrintsEighteenBitsPerStep) {
  const auto f = write("trace.csv", "step,mx,my,mz\n1,2,0,-3\n2,4,0,-3\n3,3,0.05,-1\n");
  const ToolRun r = run("slopes --flat 10 --zero-band 0.1 " + f.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out,
            "# Xp,Xn,X,Yp,Yn,Y,Zp,Zn,Z above zero, then the same nine below zero\n"
            "1,0,0,0,0,1,0,0,0,0,0,0,0,0,1,0,0,1\n"
            "1,0,0,0,0,1,0,0,0,0,0,0,0,0,1,0,0,1\n"
            "0,1,0,0,0,1,0,0,0,0,0,0,0,0,1,1,0,0\n");
  // Its output feeds art1 directly.
  const auto bits = write("bits.csv", r.out);
  EXPECT_EQ(run("art1 --rho 0.9 " + bits.string()).status, 0);
}

// Issue 14 item 13 through the tool itself: a FIFO (once a hang), a device (once an endless
// read of /dev/zero) and a directory (once "empty file") are refused at once, naming the file
// and what it is. `timeout` turns a hang back into a failure (exit 124) instead of a stuck test.
TEST_F(NncTool, KbCheckRefusesAFifoADeviceAndADirectoryWithoutReadingThem) {
  const auto fifo = dir_.path() / "fifo.kb";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const struct {
    std::string file, what;
  } cases[] = {{fifo.string(), "a FIFO"},
               {"/dev/zero", "a character device"},
               {dir_.path().string(), "a directory"}};
  for (const auto& c : cases) {
    const ToolRun r = run_bounded("kb check " + c.file);
    EXPECT_EQ(r.status, 2) << c.file << ": " << r.err;
    EXPECT_EQ(r.err, "rac-nnc: " + c.file + ":0: not a knowledge base file: " + c.what + "\n");
  }
}

}  // namespace
