#include <gtest/gtest.h>

#include "io/console/line_framer.hpp"

namespace rac::console {
namespace {

struct Seen {
  std::vector<std::string> lines;  // "<too long N>" for over-long lines
};

Seen feed(LineFramer& framer, std::string_view bytes, std::size_t chunk = 0) {
  Seen seen;
  const auto sink = [&seen](const FramedLine& line) {
    seen.lines.push_back(line.too_long ? "<too long " + std::to_string(line.length) + ">"
                                       : std::string(line.text));
    return true;
  };
  if (chunk == 0) chunk = bytes.size();
  for (std::size_t at = 0; at < bytes.size(); at += chunk)
    framer.feed(bytes.substr(at, chunk), sink);
  return seen;
}

TEST(LineFramer, CutsLinesAndDropsTheCarriageReturnOfCrLf) {
  LineFramer framer;
  EXPECT_EQ(feed(framer, "status\nbias\r\n\nkb show").lines,
            (std::vector<std::string>{"status", "bias", ""}));
  EXPECT_EQ(framer.pending_bytes(), 7u);
  EXPECT_EQ(feed(framer, "\n").lines, (std::vector<std::string>{"kb show"}));
}

TEST(LineFramer, GivesTheSameLinesWhateverTheChunking) {
  const std::string stream = "place 1 2 3\nlearn on\r\n" + std::string(300, 'x') + "\nstatus\n";
  for (const std::size_t chunk : {1u, 2u, 7u, 64u, 1000u}) {
    LineFramer framer;
    EXPECT_EQ(feed(framer, stream, chunk).lines,
              (std::vector<std::string>{"place 1 2 3", "learn on", "<too long 300>", "status"}))
        << chunk;
  }
}

TEST(LineFramer, AcceptsExactlyTheLimitAndRefusesOneByteMore) {
  LineFramer framer;
  const std::string at_limit(kMaxLineBytes, 'a');
  EXPECT_EQ(feed(framer, at_limit + "\n").lines, (std::vector<std::string>{at_limit}));
  EXPECT_EQ(feed(framer, at_limit + "\r\n").lines, (std::vector<std::string>{at_limit}));
  EXPECT_EQ(feed(framer, at_limit + "b\n").lines, (std::vector<std::string>{"<too long 257>"}));
}

TEST(LineFramer, HoldsNoMoreThanOneLineOfAHugeLineAndRecoversAfterIt) {
  LineFramer framer;
  const std::string huge(1 << 20, 'z');
  EXPECT_TRUE(feed(framer, huge, 4096).lines.empty());
  EXPECT_EQ(framer.pending_bytes(), huge.size());
  EXPECT_EQ(feed(framer, "\nstatus\n").lines,
            (std::vector<std::string>{"<too long 1048576>", "status"}));
}

TEST(LineFramer, StopsConsumingWhenTheSinkSaysSo) {
  LineFramer framer;
  int calls = 0;
  const bool went_on = framer.feed("quit\nstatus\n", [&calls](const FramedLine&) {
    ++calls;
    return false;
  });
  EXPECT_FALSE(went_on);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace rac::console
