#include <gtest/gtest.h>

#include "io/console/command_registry.hpp"
#include "io/console/console_error.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console {
namespace {

Reply run(const CommandRegistry& registry, std::string_view line) {
  const Tokens tokens = tokenise(line);
  EXPECT_TRUE(tokens.ok()) << tokens.error;
  return registry.dispatch(tokens.words, 7);
}

std::string wire(const CommandRegistry& registry, std::string_view line) {
  return format_reply(run(registry, line));
}

class CommandRegistryTest : public ::testing::Test {
 protected:
  test::TestCell cell_;
  CommandRegistry registry_ = test::make_test_registry(cell_);
};

TEST_F(CommandRegistryTest, RunsAHandlerWithItsValidatedArguments) {
  EXPECT_EQ(wire(registry_, "status"), "OK state=idle");
  EXPECT_EQ(wire(registry_, "place -2.5 -2.5 0"), "OK placed -2.5 -2.5 0");
  EXPECT_EQ(wire(registry_, "learn start"), "OK learning start");
  EXPECT_EQ(cell_.place_calls, 1);
  EXPECT_EQ(cell_.learn_calls, 1);
}

TEST_F(CommandRegistryTest, UnknownCommandsAreNamed) {
  EXPECT_EQ(wire(registry_, "Status"),
            "ERR unknown-command 'Status' is not a command; 'help' lists them");
}

TEST_F(CommandRegistryTest, WrongArgumentCountsAreRefusedBeforeTheHandler) {
  EXPECT_EQ(wire(registry_, "place 1 2"),
            "ERR bad-arguments place takes 3 argument(s), got 2; usage: place <dx> <dy> <drz>");
  EXPECT_EQ(wire(registry_, "status now"),
            "ERR bad-arguments status takes 0 argument(s), got 1; usage: status");
  EXPECT_EQ(wire(registry_, "echo 1 2 3 4 5 6 7 8 9"),
            "ERR bad-arguments echo takes 0..8 argument(s), got 9; usage: echo [<word>] "
            "[<word>] [<word>] [<word>] [<word>] [<word>] [<word>] [<word>]");
  EXPECT_EQ(cell_.place_calls, 0);
}

TEST_F(CommandRegistryTest, ArgumentsFailingTheirChecksAreRefusedWithTheReason) {
  EXPECT_EQ(wire(registry_, "place 1 x 0"),
            "ERR bad-arguments place: argument 2 (dy) 'x' not a number");
  EXPECT_EQ(wire(registry_, "place 1 2 200"),
            "ERR bad-arguments place: argument 3 (drz) '200' out of range [-180, 180]");
  EXPECT_EQ(wire(registry_, "place nan 0 0"),
            "ERR bad-arguments place: argument 1 (dx) 'nan' not a number");
  EXPECT_EQ(wire(registry_, "place 1e400 0 0"),
            "ERR bad-arguments place: argument 1 (dx) '1e400' not a number");
  EXPECT_EQ(wire(registry_, "learn maybe"),
            "ERR bad-arguments learn: argument 1 (on|off|start|stop) 'maybe' must be one of "
            "on|off|start|stop");
  EXPECT_EQ(wire(registry_, "kb load ''"),
            "ERR bad-arguments kb load: argument 1 (FILE) '' must not be empty");
  EXPECT_EQ(cell_.place_calls, 0);
  EXPECT_EQ(cell_.learn_calls, 0);
}

TEST_F(CommandRegistryTest, GroupsNameTheirSubcommands) {
  EXPECT_EQ(wire(registry_, "kb"), "ERR bad-arguments kb needs a subcommand: load|save|show");
  EXPECT_EQ(wire(registry_, "kb frob"),
            "ERR bad-arguments kb: unknown subcommand 'frob' (load|save|show)");
  EXPECT_EQ(wire(registry_, "kb save \"/tmp/a b.ekb\""), "OK saved /tmp/a b.ekb");
  EXPECT_EQ(wire(registry_, "kb show"), "OK patterns=0");
}

TEST_F(CommandRegistryTest, AThrowingHandlerBecomesErrFailed) {
  EXPECT_EQ(wire(registry_, "boom"), "ERR failed boom: sensor on fire");
}

TEST_F(CommandRegistryTest, UsageListsOptionalArgumentsInBrackets) {
  EXPECT_EQ(CommandRegistry::usage(*registry_.find("place")), "place <dx> <dy> <drz>");
  EXPECT_EQ(CommandRegistry::usage(*registry_.find("kb load")), "kb load <FILE>");
  EXPECT_TRUE(registry_.is_group("kb"));
  EXPECT_FALSE(registry_.is_group("k"));
}

TEST(CommandRegistry, RefusesInconsistentRegistrations) {
  const auto ok = [](const CommandCall&) { return Reply::success(); };
  CommandRegistry registry;
  registry.add_simple("kb show", "x", ok);
  EXPECT_THROW(registry.add_simple("kb show", "again", ok), ConsoleError);
  EXPECT_THROW(registry.add_simple("kb", "clashes with its group", ok), ConsoleError);
  EXPECT_THROW(registry.add_simple("help", "reserved", ok), ConsoleError);
  EXPECT_THROW(registry.add_simple("quit", "reserved", ok), ConsoleError);
  EXPECT_THROW(registry.add_simple("Status", "upper case", ok), ConsoleError);
  EXPECT_THROW(registry.add_simple("a b c", "three words", ok), ConsoleError);
  EXPECT_THROW(registry.add_simple("", "empty", ok), ConsoleError);
  EXPECT_THROW(registry.add_simple("nohandler", "x", Handler{}), ConsoleError);
  EXPECT_THROW(registry.add({.name = "x",
                             .args = {{"a"}},
                             .min_args = 2,
                             .max_args = 1,
                             .summary = "",
                             .handler = ok}),
               ConsoleError);
  EXPECT_THROW(
      registry.add(
          {.name = "y", .args = {}, .min_args = 0, .max_args = 1, .summary = "", .handler = ok}),
      ConsoleError);
  registry.add_simple("status", "fine", ok);
  EXPECT_THROW(registry.add_simple("status now", "clashes with command", ok), ConsoleError);
}

TEST(Validators, NumbersAndIntegersParseStrictly) {
  EXPECT_EQ(parse_number("-2.5"), -2.5);
  EXPECT_EQ(parse_number("+1e-3"), 1e-3);
  EXPECT_FALSE(parse_number(""));
  EXPECT_FALSE(parse_number("1.5mm"));
  EXPECT_FALSE(parse_number("inf"));
  EXPECT_EQ(parse_integer("120"), 120);
  EXPECT_FALSE(parse_integer("12.0"));
  EXPECT_EQ(integer_in(1, 10)("11"), "out of range [1, 10]");
  EXPECT_EQ(integer_in(1, 10)("10"), std::nullopt);
  EXPECT_EQ(number_in(-1.5, 1.5)("1.5"), std::nullopt);
  EXPECT_EQ(number_in(-1.5, 1.5)("1.6"), "out of range [-1.5, 1.5]");
}

}  // namespace
}  // namespace rac::console
