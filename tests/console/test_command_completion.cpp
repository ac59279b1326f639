// rac-console's completion table, read from a real registry's `help` reply.
#include <gtest/gtest.h>

#include "io/console/command_completion.hpp"
#include "io/console/line_protocol.hpp"
#include "io/console/server_core.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console::test {
namespace {

std::string help_text(const CommandRegistry& registry) {
  std::string text;
  for (const auto& line : format_reply_lines(help_reply(registry, {}))) text += line + "\n";
  return text;
}

using Words = std::vector<std::string>;

TEST(CommandCompletion, CompletesNamesSubcommandsAndChoicesFromTheServersHelp) {
  TestCell cell;
  CommandRegistry registry = make_test_registry(cell);
  registry.add({.name = "wrench",
                .args = {choice("units", {"lb", "si"})},
                .min_args = 0,
                .max_args = 1,
                .summary = "the wrench",
                .handler = [](const CommandCall&) { return Reply::success(); }});
  CommandCompletion completion;
  completion.load_help(help_text(registry));
  EXPECT_GT(completion.size(), 10u);
  EXPECT_EQ(completion.complete({}, "sta"), Words{"status"});
  EXPECT_EQ(completion.complete({}, "kb"), Words{"kb"});
  EXPECT_EQ(completion.complete({"kb"}, "s"), (Words{"save", "show"}));
  EXPECT_EQ(completion.complete({"learn"}, "st"), (Words{"start", "stop"}));
  EXPECT_EQ(completion.complete({"wrench"}, ""), (Words{"lb", "si"}));
  EXPECT_EQ(completion.complete({"help"}, "es"), Words{"estop"});
  EXPECT_EQ(completion.complete({"subscribe"}, "to"), Words{}) << "free text completes nothing";
  EXPECT_EQ(completion.complete({"kb", "load"}, "/et"), Words{}) << "never file names";
  EXPECT_EQ(completion.complete({"frobnicate"}, ""), Words{});
}

}  // namespace
}  // namespace rac::console::test
