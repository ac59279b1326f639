#include <gtest/gtest.h>

#include "io/console/line_protocol.hpp"

namespace rac::console {
namespace {

std::vector<std::string> words(std::string_view line) {
  const Tokens tokens = tokenise(line);
  EXPECT_TRUE(tokens.ok()) << line << ": " << tokens.error;
  return tokens.words;
}

std::string error_of(std::string_view line) { return tokenise(line).error; }

TEST(LineProtocol, ErrorCodesRoundTripThroughTheirWireNames) {
  for (const auto code : {ErrorCode::kUnknownCommand, ErrorCode::kBadArguments,
                          ErrorCode::kLineTooLong, ErrorCode::kBadBytes, ErrorCode::kBusy,
                          ErrorCode::kNotAllowed, ErrorCode::kUnauthorised, ErrorCode::kFailed}) {
    EXPECT_EQ(parse_error_code(wire_name(code)), code) << wire_name(code);
  }
  EXPECT_EQ(wire_name(ErrorCode::kLineTooLong), "line-too-long");
  EXPECT_FALSE(parse_error_code("nope"));
}

TEST(LineProtocol, RepliesAreOneLineOkOrErrWithCode) {
  EXPECT_EQ(format_reply(Reply::success()), "OK");
  EXPECT_EQ(format_reply(Reply::success("state=idle")), "OK state=idle");
  EXPECT_EQ(format_reply(Reply::error(ErrorCode::kBusy, "insert is running")),
            "ERR busy insert is running");
  EXPECT_EQ(format_reply(Reply::success("a\nb\rc\x01")), "OK a?b?c?");
}

TEST(LineProtocol, EventsCarryAOneWordTopic) {
  EXPECT_EQ(format_event("insert", "done ok"), "EVENT insert done ok");
  EXPECT_EQ(format_event("two words", "x\ny"), "EVENT two-words x?y");
  EXPECT_EQ(format_event("", ""), "EVENT event");
}

TEST(LineProtocol, BannerSaysWhenAuthIsRequired) {
  EXPECT_EQ(classify_server_line(format_banner("rac", false)), ServerLineKind::kBanner);
  EXPECT_EQ(format_banner("rac", true).find("auth required") == std::string::npos, false);
  EXPECT_EQ(format_banner("rac", false).find("auth required"), std::string::npos);
}

TEST(LineProtocol, ClassifiesServerLinesByTheirFirstWord) {
  EXPECT_EQ(classify_server_line("OK"), ServerLineKind::kOk);
  EXPECT_EQ(classify_server_line("OK bye"), ServerLineKind::kOk);
  EXPECT_EQ(classify_server_line("OKAY"), ServerLineKind::kOther);
  EXPECT_EQ(classify_server_line("ERR busy x"), ServerLineKind::kErr);
  EXPECT_EQ(classify_server_line("EVENT insert done"), ServerLineKind::kEvent);
  EXPECT_EQ(classify_server_line(""), ServerLineKind::kOther);
}

TEST(LineProtocol, RefusesEveryByteOutsidePrintableAsciiAndTab) {
  for (int byte = 0; byte < 256; ++byte) {
    const std::string line = std::string("status ") + static_cast<char>(byte);
    const bool allowed = byte == '\t' || (byte >= 0x20 && byte <= 0x7E);
    const auto problem = check_line_bytes(line);
    EXPECT_EQ(!problem.has_value(), allowed) << byte;
    if (problem) {
      EXPECT_EQ(problem->code, ErrorCode::kBadBytes);
      EXPECT_NE(problem->text.find("offset 7"), std::string::npos) << problem->text;
    }
  }
}

TEST(LineProtocol, BlankAndCommentLinesAreIgnoredOthersAnswered) {
  EXPECT_TRUE(is_ignorable(""));
  EXPECT_TRUE(is_ignorable(" \t "));
  EXPECT_TRUE(is_ignorable("  # a comment"));
  EXPECT_FALSE(is_ignorable("status # trailing"));
  EXPECT_FALSE(expects_reply("\r"));
  EXPECT_FALSE(expects_reply("# note"));
  EXPECT_TRUE(expects_reply("status\r"));
  EXPECT_TRUE(expects_reply("# \x01"));  // bad bytes are refused even in a comment
  EXPECT_TRUE(expects_reply(std::string(kMaxLineBytes + 1, ' ')));
}

TEST(LineProtocol, SplitsWordsOnRunsOfBlanks) {
  EXPECT_EQ(words("  place\t-2.5  -2.5 0 "),
            (std::vector<std::string>{"place", "-2.5", "-2.5", "0"}));
  EXPECT_TRUE(words("   ").empty());
}

TEST(LineProtocol, QuotesGroupAndJoinLikeTheShell) {
  EXPECT_EQ(words(R"(kb load "my kb.ekb")"), (std::vector<std::string>{"kb", "load", "my kb.ekb"}));
  EXPECT_EQ(words(R"(echo 'a "b"' "c 'd'")"),
            (std::vector<std::string>{"echo", "a \"b\"", "c 'd'"}));
  EXPECT_EQ(words(R"(a"b c"d)"), (std::vector<std::string>{"ab cd"}));
  EXPECT_EQ(words(R"(echo "" '')"), (std::vector<std::string>{"echo", "", ""}));
  EXPECT_EQ(words(R"("say \"hi\" \\ \n")"), (std::vector<std::string>{R"(say "hi" \ \n)"}));
  EXPECT_EQ(words(R"(a\ b \'c)"), (std::vector<std::string>{"a b", "'c"}));
  EXPECT_EQ(words(R"('\')"), (std::vector<std::string>{"\\"}));
}

TEST(LineProtocol, BadQuotingIsAnErrorWithAReason) {
  EXPECT_EQ(error_of(R"(kb load "unfinished)"), "unterminated \" quote");
  EXPECT_EQ(error_of("echo 'x"), "unterminated ' quote");
  EXPECT_EQ(error_of("echo x\\"), "trailing backslash at end of line");
  EXPECT_TRUE(tokenise("echo 'x").words.empty());
}

TEST(LineProtocol, RefusesMoreWordsThanALineMayHold) {
  std::string line;
  for (std::size_t i = 0; i < kMaxWords; ++i) line += "w ";
  EXPECT_EQ(words(line).size(), kMaxWords);
  EXPECT_EQ(error_of(line + "w"), "more than 16 words");
}

TEST(LineProtocol, QuotedWordsTokeniseBackUnchanged) {
  for (const std::string word :
       {"plain", "two words", "", "q\"uote", "back\\slash", "it's", "#x"}) {
    EXPECT_EQ(words("cmd " + quote_word(word)), (std::vector<std::string>{"cmd", word})) << word;
  }
}

}  // namespace
}  // namespace rac::console
