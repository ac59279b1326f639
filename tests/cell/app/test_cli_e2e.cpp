// What every tool's command line promises (cli/cli.hpp): --version names the tool, the
// project version and the git revision; --help shows the defaults and the exit codes; a bad
// option or an unknown subcommand is a usage error (exit 2, CLI11's own codes never leak out)
// that names what was wrong. Run on the built executables, each as its own process.
#include <gtest/gtest.h>

#include <chrono>
#include <regex>
#include <string>

#include "tests/support/program_run.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using ToolRun = rac::test::ProgramRun;

// Runs `tool args` (words without spaces) with stdin empty and stdout and stderr captured apart.
ToolRun run(const std::string& tool, const std::string& args) {
  return rac::test::run_program(tool, args, rac::test::Stderr::kApart, {},
                                std::chrono::seconds(120));
}

const char* const kTools[] = {"rac",     "rac-console", "rac-latency", "rac-nnc",
                              "cellsim", "jr3sim",      "valsim"};

class EveryTool : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryTool, VersionNamesToolVersionAndRevision) {
  const ToolRun r = run(GetParam(), "--version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::regex line(std::string("^") + GetParam() +
                        R"( [0-9]+\.[0-9]+\.[0-9]+ \(git ([0-9a-f]+(-dirty)?|unknown)\)\n$)");
  EXPECT_TRUE(std::regex_match(r.out, line)) << "--version printed: " << r.out;
}

TEST_P(EveryTool, HelpShowsTheExitCodes) {
  const ToolRun r = run(GetParam(), "--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Exit codes: 0 ok"), std::string::npos) << r.out;
}

TEST_P(EveryTool, AnUnknownOptionIsAUsageError) {
  const ToolRun r = run(GetParam(), "--no-such-option");
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("--no-such-option"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "") << "a usage error goes to stderr";
}

INSTANTIATE_TEST_SUITE_P(Tools, EveryTool, ::testing::ValuesIn(kTools), [](const auto& info) {
  std::string name = info.param;
  for (char& c : name) c = c == '-' ? '_' : c;
  return name;
});

TEST(RacCli, AnUnknownSubcommandIsNamed) {
  const ToolRun r = run("rac", "bogus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'bogus'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("campaign"), std::string::npos) << "lists the subcommands: " << r.err;
}

TEST(RacCli, NoSubcommandIsAUsageError) {
  const ToolRun r = run("rac", "");
  EXPECT_EQ(r.exit_code, 2) << r.err;
}

TEST(RacCli, SubcommandHelpShowsDefaultsAndExitCodes) {
  const ToolRun r = run("rac", "campaign --help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("=sim"), std::string::npos) << "--clock default: " << r.out;
  EXPECT_NE(r.out.find("Exit codes"), std::string::npos) << r.out;
}

TEST(RacCli, AValueOutOfRangeIsAUsageError) {
  const ToolRun r = run("rac", "campaign circular-chamfered --clock sometimes");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("sometimes"), std::string::npos) << r.err;
}

TEST(RacCli, AMissingCampaignIsAUsageError) {
  const ToolRun r = run("rac", "campaign no-such-campaign");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("no-such-campaign"), std::string::npos) << r.err;
}

TEST(RacCli, PlotOfAMissingReportIsAUsageErrorNamingTheFile) {
  const ToolRun r = run("rac", "plot /nonexistent/report.json");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/report.json"), std::string::npos) << r.err;
}

}  // namespace
