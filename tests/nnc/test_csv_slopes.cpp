// CSV reading for the tool and the slope encoder, on inputs checked by hand.
#include <gtest/gtest.h>

#include "nnc/csv_reader.hpp"
#include "nnc/errors.hpp"
#include "nnc/slope_encoder.hpp"

namespace rac::nnc {
namespace {

std::string error_of(void (*f)(const std::string&), const std::string& text) {
  try {
    f(text);
  } catch (const CsvError& e) {
    return e.what();
  }
  return "";
}

TEST(NncCsv, SkipsCommentsAndEmptyLinesAndKeepsLineNumbers) {
  const CsvTable t = read_csv("# c\n1, 0 ,1\n\n  \n0,1,1\r\n", "f.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 2u);
  EXPECT_EQ(t.rows[1].line, 5u);
  EXPECT_EQ(t.rows[0].fields, (std::vector<std::string>{"1", "0", "1"}));
  const Eigen::MatrixXd bits = parse_binary_rows(t);
  EXPECT_EQ(bits.rows(), 3);
  EXPECT_EQ(bits.cols(), 2);
  EXPECT_EQ(bits(1, 1), 1.0);
}

TEST(NncCsv, BinaryRowsRejectOtherValuesUnevenRowsAndEmptyPatterns) {
  auto binary = [](const std::string& s) { (void)parse_binary_rows(read_csv(s, "f.csv")); };
  EXPECT_EQ(error_of(binary, "1,0\n1,2\n"), "f.csv:2: field 2 is '2', expected 0 or 1");
  EXPECT_EQ(error_of(binary, "1,0\n1,0,1\n"), "f.csv:2: row has 3 fields, expected 2 like line 1");
  EXPECT_EQ(error_of(binary, "0,0\n"),
            "f.csv:1: row has no 1 (ART-1 cannot code an empty pattern)");
  EXPECT_EQ(error_of(binary, "# only a comment\n"),
            "f.csv:0: no data rows (only comments or empty lines)");
  EXPECT_EQ(error_of(binary, std::string("1,0\n1\0,0\n", 9)), "f.csv:2: NUL byte in a text file");
}

TEST(NncCsv, LabelledRowsKeepLabelsVerbatimAndCheckTheUnitInterval) {
  const LabelledRows rows = parse_labelled_rows(read_csv("0,1.0,X+\n0.25,0.5,Rz-\n", "f.csv"));
  EXPECT_EQ(rows.inputs.rows(), 2);
  EXPECT_EQ(rows.labels, (std::vector<std::string>{"X+", "Rz-"}));
  EXPECT_DOUBLE_EQ(rows.inputs(0, 1), 0.25);
  auto labelled = [](const std::string& s) { (void)parse_labelled_rows(read_csv(s, "f.csv")); };
  EXPECT_EQ(error_of(labelled, "0.5,A\n1.5,B\n"), "f.csv:2: field 1 is 1.5, outside [0, 1]");
  EXPECT_EQ(error_of(labelled, "0.5,A\nnan,B\n"), "f.csv:2: field 1 is not a number: 'nan'");
  EXPECT_EQ(error_of(labelled, "A\n"), "f.csv:1: row needs at least one input value and a label");
  EXPECT_EQ(error_of(labelled, "0.5,A\n0.5,0.5,B\n"),
            "f.csv:2: row has 3 fields, expected 2 (1 inputs and a label)");
}

TEST(NncSlopes, EncodesSlopeAndSidePerAxis) {
  const CsvTable t = read_csv("step,mx,my,mz\n1,2,0,-3\n2,4,0,-3\n3,3,0.05,-1\n", "t.csv");
  SlopeEncoderConfig c;
  c.flat_deg = 10;
  c.zero_band = 0.1;
  const auto bits = encode_slopes(parse_trace(t), c);
  ASSERT_EQ(bits.size(), 3u);
  // Step 1 (forward difference): mx rises 2 (63 deg) above zero; my flat at 0 (both halves);
  // mz flat below zero.
  const SlopeBits first = {1, 0, 0, 0, 0, 1, 0, 0, 0, /* below */ 0, 0, 0, 0, 0, 1, 0, 0, 1};
  EXPECT_EQ(bits[0], first);
  EXPECT_EQ(bits[1], first);
  // Step 3: mx falls 1 (-45 deg) above zero; my rises 0.05 (2.9 deg: flat) within the band;
  // mz rises 2 below zero.
  const SlopeBits third = {0, 1, 0, 0, 0, 1, 0, 0, 0, /* below */ 0, 0, 0, 0, 0, 1, 1, 0, 0};
  EXPECT_EQ(bits[2], third);
}

TEST(NncSlopes, MomentPerStepSetsWhatCountsAsFlat) {
  const CsvTable t = read_csv("1,0,0,0\n2,1,0,0\n", "t.csv");
  SlopeEncoderConfig c;
  c.flat_deg = 30;
  c.moment_per_step = 1.0;  // 45 deg: not flat
  EXPECT_EQ(encode_slopes(parse_trace(t), c)[1][0], 1);
  c.moment_per_step = 4.0;  // atan(0.25) = 14 deg: flat
  EXPECT_EQ(encode_slopes(parse_trace(t), c)[1][2], 1);
}

TEST(NncSlopes, BadTracesAreRefusedWithTheirLine) {
  auto trace = [](const std::string& s) { (void)parse_trace(read_csv(s, "t.csv")); };
  EXPECT_EQ(error_of(trace, "1,0,0,0\n1,0,0,0\n"),
            "t.csv:2: step 1 does not increase (previous row has 1)");
  EXPECT_EQ(error_of(trace, "1,0,0\n"), "t.csv:1: row has 3 fields, expected 4 (step,mx,my,mz)");
  EXPECT_EQ(error_of(trace, "1,0,x,0\n"), "t.csv:1: moment is not a finite number: 'x'");
  SlopeEncoderConfig c;
  c.flat_deg = 90;
  EXPECT_THROW(validate(c), ParameterError);
}

}  // namespace
}  // namespace rac::nnc
