// Issue 14 items 5, 12, 13 and 14: odd or hostile files in place of a knowledge base. Errors
// name the file and line but never show a foreign file's content; full scales are bounded to
// what a JR3 measures; only regular files of bounded size are read (no hang on a FIFO, no
// endless read of /dev/zero); stale temporaries of killed saves are cleaned up.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "nnc/derived_pkb.hpp"
#include "nnc/errors.hpp"
#include "nnc/kb_file.hpp"
#include "rt/core/process/child_process.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::nnc {
namespace {

std::string load_error(const std::filesystem::path& path) {
  try {
    (void)load_knowledge_base(path);
  } catch (const KnowledgeBaseError& e) {
    return e.what();
  }
  return "";
}

TEST(KbHostileFiles, AForeignFileIsNotEchoedInTheError) {
  rac::test::TempDir dir;
  const auto file = dir / "environ";
  std::ofstream(file) << "RAC_CONSOLE_TOKEN=s3cret-token-0123456789" << '\0' << "HOME=/root"
                      << '\0';
  const std::string error = load_error(file);
  EXPECT_NE(error.find(file.string()), std::string::npos) << error;
  EXPECT_NE(error.find("not a RAC knowledge base"), std::string::npos) << error;
  EXPECT_EQ(error.find("s3cret"), std::string::npos) << error;
  EXPECT_EQ(error.find("RAC_CONSOLE"), std::string::npos) << error;
}

TEST(KbHostileFiles, AnUnknownRecordIsNotEchoed) {
  const std::string text = "format,rac-kb,1\npassword=hunter2,x\n";
  try {
    (void)parse_knowledge_base(text, "kb.csv");
    FAIL() << "parsed";
  } catch (const KnowledgeBaseError& e) {
    EXPECT_EQ(std::string(e.what()).find("hunter2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("kb.csv:2"), std::string::npos) << e.what();
  }
}

std::string with_scaling(const std::string& fx) {
  std::string text = format_knowledge_base(derived_pkb(PkbKind::kChamfered));
  const auto at = text.find("fx=");
  text.replace(at, text.find(',', at) - at, "fx=" + fx);
  return text;
}

TEST(KbHostileFiles, FullScalesOutsideWhatAJr3MeasuresAreRefused) {
  for (const char* fx : {"1e300", "1e-300", "0.01", "5000"}) {
    try {
      (void)parse_knowledge_base(with_scaling(fx), "kb.csv");
      FAIL() << "fx=" << fx << " loaded";
    } catch (const KnowledgeBaseError& e) {
      EXPECT_NE(std::string(e.what()).find("fx full scale"), std::string::npos) << e.what();
    }
  }
}

TEST(KbHostileFiles, ADirectoryFifoOrDeviceIsRefusedWithoutReading) {
  rac::test::TempDir dir;
  std::filesystem::create_directory(dir / "kb.csv");
  EXPECT_NE(load_error(dir / "kb.csv").find("not a knowledge base file: a directory"),
            std::string::npos);
  ASSERT_EQ(::mkfifo((dir / "fifo.csv").c_str(), 0600), 0);
  EXPECT_NE(load_error(dir / "fifo.csv").find("a FIFO"), std::string::npos);  // no hang
  EXPECT_NE(load_error("/dev/zero").find("a character device"), std::string::npos);
}

TEST(KbHostileFiles, AFileLargerThanTheLimitIsRefusedNotReadToTheEnd) {
  rac::test::TempDir dir;
  const auto file = dir / "big.csv";
  std::filesystem::resize_file((std::ofstream(file), file), kMaxKbFileBytes + 1);
  EXPECT_NE(load_error(file).find("larger than"), std::string::npos) << load_error(file);
}

pid_t a_finished_process() {
  rac::rt::ChildProcess child({"/bin/true"});
  (void)child.wait();
  return child.pid();  // reaped: this pid runs no process now (until the kernel reuses it)
}

TEST(KbHostileFiles, StaleTemporariesOfDeadSavesAreRemovedLiveOnesKept) {
  rac::test::TempDir dir;
  const auto ekb = dir / "ekb.kb";
  const auto dead = dir / (".ekb.kb.tmp." + std::to_string(a_finished_process()) + ".3");
  const auto live = dir / (".ekb.kb.tmp." + std::to_string(::getpid()) + ".1");
  const auto other = dir / ".other.kb.tmp.1.1";  // not this file's naming
  for (const auto& p : {dead, live, other}) std::ofstream(p) << "format,rac-kb,1\n";
  EXPECT_EQ(remove_stale_temporaries(ekb), 1u);
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(live));
  EXPECT_TRUE(std::filesystem::exists(other));
}

}  // namespace
}  // namespace rac::nnc
