// Issue 14 item 6: knowledge-base paths from the console stay inside the KB directory, and a
// save never replaces a file that is not a knowledge base without --force.
#include <gtest/gtest.h>

#include <fstream>

#include "nnc/derived_pkb.hpp"
#include "nnc/kb_file.hpp"
#include "rt/cell/config/kb_paths.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::cell {
namespace {

std::string refusal(const std::filesystem::path& kb_dir, const std::string& arg) {
  try {
    (void)confined_kb_path(kb_dir, arg);
  } catch (const KbPathError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(KbPaths, ConsolePathsStayInsideTheKbDirectory) {
  rac::test::TempDir dir;
  const auto kb_dir = dir / "kb";
  std::filesystem::create_directories(kb_dir / "sub");
  EXPECT_EQ(confined_kb_path(kb_dir, "ekb.kb").filename(), "ekb.kb");
  EXPECT_EQ(refusal(kb_dir, "sub/mine.kb"), "accepted");
  EXPECT_NE(refusal(kb_dir, "../x.kb").find("'..' is not allowed"), std::string::npos);
  EXPECT_NE(refusal(kb_dir, "sub/../../x.kb").find("'..'"), std::string::npos);
  EXPECT_NE(refusal(kb_dir, "/etc/passwd").find("an absolute path"), std::string::npos);
  EXPECT_NE(refusal(kb_dir, (kb_dir / "ekb.kb").string()).find("absolute"), std::string::npos);
  std::filesystem::create_directory_symlink("/etc", kb_dir / "out");
  EXPECT_NE(refusal(kb_dir, "out/passwd").find("leads out of the KB directory"), std::string::npos);
  std::filesystem::create_symlink("/etc/passwd", kb_dir / "link.kb");
  EXPECT_NE(refusal(kb_dir, "link.kb").find("leads out"), std::string::npos);
}

TEST(KbPaths, ASaveNeverReplacesANonKnowledgeBaseWithoutForce) {
  rac::test::TempDir dir;
  const auto notes = dir / "notes.txt";
  std::ofstream(notes) << "my notes\n";
  EXPECT_THROW(check_kb_save_target(notes, false), KbPathError);
  EXPECT_NO_THROW(check_kb_save_target(notes, true));
  const auto kb = dir / "ekb.kb";
  nnc::save_knowledge_base(nnc::derived_pkb(nnc::PkbKind::kChamfered), kb);
  EXPECT_NO_THROW(check_kb_save_target(kb, false));              // a KB may be replaced
  EXPECT_NO_THROW(check_kb_save_target(dir / "new.kb", false));  // a new file
  std::filesystem::create_symlink(kb, dir / "link.kb");
  EXPECT_THROW(check_kb_save_target(dir / "link.kb", true), KbPathError);  // never through
}

}  // namespace
}  // namespace rac::cell
