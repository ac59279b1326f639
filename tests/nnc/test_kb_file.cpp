// Knowledge-base files: round trip, atomic save, and every way a file can be broken.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "nnc/derived_pkb.hpp"
#include "nnc/errors.hpp"
#include "nnc/kb_file.hpp"
#include "nnc/text_fields.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::nnc {
namespace {

KnowledgeBase sample_kb() {
  KnowledgeBase kb = derived_pkb(PkbKind::kChamfered);
  Pattern p;
  p << 0.1, 0.2, 0.30000000000000004, 0.4, 0.5, 1.0 / 3.0;  // needs all 17 digits
  EXPECT_TRUE(kb.try_add_learnt(p, Motion::kRyMinus, 7, 23));
  return kb;
}

/// Rewrites the checksum line so that only the deliberate damage is reported.
std::string with_fixed_checksum(std::string text) {
  const auto at = text.find("checksum,");
  std::string records;
  std::istringstream in(text.substr(0, at));
  for (std::string line; std::getline(in, line);) {
    const auto t = text::trim(line);
    if (!t.empty() && t.front() != '#') records += std::string(t) + "\n";
  }
  return text.substr(0, at) + "checksum,fnv1a64," + kb_checksum(records) + "\n";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

/// Parses and returns the error message ("" if it parsed).
std::string error_of(const std::string& text) {
  try {
    (void)parse_knowledge_base(text, "kb.csv");
  } catch (const KnowledgeBaseError& e) {
    return e.what();
  }
  return "";
}

TEST(NncKbFile, RoundTripKeepsEveryBitOfEveryPair) {
  const KnowledgeBase kb = sample_kb();
  const KnowledgeBase back = parse_knowledge_base(format_knowledge_base(kb, "a header"), "x");
  EXPECT_TRUE(back == kb);
  EXPECT_EQ(back.pkb_size(), 12u);
  EXPECT_EQ(back.learnt_size(), 1u);
  EXPECT_EQ(back.pairs().back().insertion, 7u);
  EXPECT_EQ(back.pairs().back().step, 23u);
}

TEST(NncKbFile, SaveThenLoadThroughTheFileSystemLeavesNoTemporaryFile) {
  const test::TempDir dir;
  const auto path = dir / "ekb.csv";
  save_knowledge_base(sample_kb(), path, "line one\nline two");
  EXPECT_TRUE(load_knowledge_base(path) == sample_kb());
  save_knowledge_base(derived_pkb(PkbKind::kChamferless), path);  // replaces atomically
  EXPECT_EQ(load_knowledge_base(path).size(), 16u);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(NncKbFile, SavingIntoAMissingDirectoryFailsAndNamesThePath) {
  const test::TempDir dir;
  try {
    save_knowledge_base(sample_kb(), dir / "missing/ekb.csv");
    FAIL() << "no error";
  } catch (const KnowledgeBaseError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

TEST(NncKbFile, FailedRenameLeavesTheTargetAndNoTemporaryFile) {
  // The last step of a save fails (the target name is a directory): the error names the
  // path, the target is untouched and the fsync'ed temporary file is removed again.
  const test::TempDir dir;
  std::filesystem::create_directory(dir / "ekb.csv");
  try {
    save_knowledge_base(sample_kb(), dir / "ekb.csv");
    FAIL() << "no error";
  } catch (const KnowledgeBaseError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot rename into place"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_directory(dir / "ekb.csv"));
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(NncKbFile, FailedLoadLeavesTheLoadedKnowledgeAsItWas) {
  const test::TempDir dir;
  std::ofstream(dir / "broken.csv") << "format,rac-kb,1\n";
  KnowledgeBase held = sample_kb();
  try {
    held = load_knowledge_base(dir / "broken.csv");
    FAIL() << "no error";
  } catch (const KnowledgeBaseError&) {
  }
  EXPECT_TRUE(held == sample_kb());
}

TEST(NncKbFile, CommentsAndBlankLinesMayBeEditedFreely) {
  std::string text = format_knowledge_base(sample_kb(), "original header");
  text = replace(text, "# original header", "# edited by hand\n\n   # indented comment\r");
  EXPECT_EQ(error_of(text), "");
}

TEST(NncKbFile, MissingFileIsLineZero) {
  try {
    (void)load_knowledge_base("/nonexistent/dir/kb.csv");
    FAIL();
  } catch (const KnowledgeBaseError& e) {
    EXPECT_EQ(e.line(), 0u);
    EXPECT_NE(e.reason().find("cannot open"), std::string::npos);
  }
}

struct Corruption {
  const char* name;
  std::string (*damage)(const std::string&);
  bool fix_checksum;
  std::size_t line;  // of the expected error; 0 = do not check
  const char* reason;
};

// kb_text(): "# h" is line 1, format 2, scaling 3, params 4, columns 5, the 12 PKB pairs
// 6-17, the learnt pair 18, checksum 19.

std::string kb_text() { return format_knowledge_base(sample_kb(), "h"); }

const Corruption kCorruptions[] = {
    {"empty", [](const std::string&) { return std::string(); }, false, 0, "empty file"},
    {"truncated", [](const std::string& t) { return t.substr(0, t.size() / 2); }, false, 0,
     "no checksum line"},
    {"no final line", [](const std::string& t) { return t.substr(0, t.find("checksum")); }, false,
     0, "no checksum line"},
    {"edited value",
     [](const std::string& t) { return replace(t, "pair,0.5,0.5,0.75", "pair,0.5,0.5,0.74"); },
     false, 19, "checksum mismatch"},
    {"bad checksum kind", [](const std::string& t) { return replace(t, "fnv1a64", "crc32"); },
     false, 19, "unknown checksum kind"},
    {"record after checksum",
     [](const std::string& t) { return t + "pair,1,1,1,1,1,1,X+,pkb,0,0\n"; }, false, 20,
     "after the checksum"},
    {"wrong format",
     [](const std::string& t) { return replace(t, "format,rac-kb,1", "format,other,1"); }, true, 2,
     "not a RAC knowledge base"},
    {"future version",
     [](const std::string& t) { return replace(t, "format,rac-kb,1", "format,rac-kb,2"); }, true, 2,
     "unsupported format version 2"},
    {"format not first", [](const std::string& t) { return replace(t, "format,rac-kb,1\n", ""); },
     true, 2, "expected 'format,rac-kb,1'"},
    {"second format",
     [](const std::string& t) { return replace(t, "scaling,", "format,rac-kb,1\nscaling,"); }, true,
     3, "second 'format'"},
    {"zero full scale", [](const std::string& t) { return replace(t, "fy=15", "fy=0"); }, true, 3,
     "fy full scale 0 is outside what a JR3 measures"},
    {"scaling key", [](const std::string& t) { return replace(t, "fy=15", "fq=15"); }, true, 3,
     "expected fy=VALUE"},
    {"nan param", [](const std::string& t) { return replace(t, "rho_a=0.2", "rho_a=nan"); }, true,
     4, "rho_a is not a finite number"},
    {"rho out of range", [](const std::string& t) { return replace(t, "rho_b=0.9", "rho_b=1.5"); },
     true, 4, "rho_b must be in [0, 1]"},
    {"fractional epochs", [](const std::string& t) { return replace(t, "epochs=2", "epochs=2.5"); },
     true, 4, "epochs must be a whole number"},
    {"missing param", [](const std::string& t) { return replace(t, ",epsilon=0.001", ""); }, true,
     4, "params record has 7 fields, expected 8"},
    {"columns renamed",
     [](const std::string& t) { return replace(t, "motion,origin", "move,origin"); }, true, 5,
     "expected 'columns,"},
    {"pair before columns",
     [](const std::string& t) {
       return replace(t, "columns,", "pair,0.5,0.5,0.5,0.5,0.5,0.5,Z-,pkb,0,0\ncolumns,");
     },
     true, 5, "before the columns record"},
    {"value above one",
     [](const std::string& t) { return replace(t, "pair,0.5,0.5,0.75", "pair,0.5,0.5,1.75"); },
     true, 7, "fz must be a number in [0, 1], got '1.75'"},
    {"value not a number",
     [](const std::string& t) { return replace(t, "pair,0.5,0.5,0.75", "pair,0.5,0.5,abc"); }, true,
     7, "fz must be a number"},
    {"unknown motion", [](const std::string& t) { return replace(t, "0.5,Z+,pkb", "0.5,Q+,pkb"); },
     true, 7, "unknown motion 'Q+'"},
    {"unknown origin",
     [](const std::string& t) { return replace(t, "0.5,Z+,pkb", "0.5,Z+,taught"); }, true, 7,
     "unknown origin 'taught'"},
    {"negative step",
     [](const std::string& t) { return replace(t, "Ry-,learnt,7,23", "Ry-,learnt,7,-1"); }, true,
     18, "step must be a whole number"},
    {"missing field",
     [](const std::string& t) { return replace(t, "Ry-,learnt,7,23", "Ry-,learnt,7"); }, true, 18,
     "pair record has 10 fields, expected 11"},
    {"pkb after learnt",
     [](const std::string& t) {
       return replace(t, "Ry-,learnt,7,23",
                      "Ry-,learnt,7,23\npair,0.5,0.5,0.5,0.5,0.5,0.5,Z-,pkb,0,0");
     },
     true, 19, "cannot follow learnt pairs"},
    {"unknown record",
     [](const std::string& t) { return replace(t, "columns,", "colour,red\ncolumns,"); }, true, 5,
     "unknown record (expected format,"},  // the foreign record itself is not echoed
    {"binary garbage",
     [](const std::string& t) {
       return replace(t, "columns,", std::string("\x01\xff\0", 3) + "\ncolumns,");
     },
     true, 5, "unknown record (expected format,"},
};

void PrintTo(const Corruption& c, std::ostream* os) { *os << c.name; }

class NncKbCorruption : public ::testing::TestWithParam<Corruption> {};

TEST_P(NncKbCorruption, FailsWithFileLineAndReason) {
  const Corruption& c = GetParam();
  std::string text = c.damage(kb_text());
  if (c.fix_checksum) text = with_fixed_checksum(text);
  const std::string error = error_of(text);
  ASSERT_NE(error, "") << c.name << " parsed";
  EXPECT_EQ(error.rfind("kb.csv:", 0), 0u) << error;
  EXPECT_NE(error.find(c.reason), std::string::npos) << c.name << ": " << error;
  if (c.line != 0) {
    EXPECT_EQ(error.rfind("kb.csv:" + std::to_string(c.line) + ":", 0), 0u) << error;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryCase, NncKbCorruption, ::testing::ValuesIn(kCorruptions),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& ch : n)
                             ch = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return n;
                         });

TEST(NncKbFile, TooManyPairsForTheCapacityIsAnError) {
  try {
    (void)parse_knowledge_base(kb_text(), "kb.csv", 5);
    FAIL();
  } catch (const KnowledgeBaseError& e) {
    EXPECT_NE(e.reason().find("capacity of 5"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 11u);  // the sixth pair (pairs start on line 6)
  }
}

}  // namespace
}  // namespace rac::nnc
