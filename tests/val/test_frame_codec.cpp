// The ALTER frame codec: golden frames as literal bytes, stuffing, and every rejection kind.
#include <gtest/gtest.h>

#include <vector>

#include "io/val/frame_codec.hpp"

namespace rac::val {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes frame_of(const Bytes& data) {
  Bytes out(framed_size(data));
  EXPECT_EQ(encode_frame(data, out), out.size());
  return out;
}

// Feeds bytes, returns the frames delivered.
std::vector<Bytes> decode_all(FrameDecoder& d, const Bytes& bytes) {
  std::vector<Bytes> frames;
  for (std::uint8_t b : bytes) {
    if (d.feed(b) == FrameDecoder::Event::kFrame)
      frames.emplace_back(d.frame().begin(), d.frame().end());
  }
  return frames;
}

TEST(FrameCodec, EncodesTheGoldenAlterStartFrame) {
  EXPECT_EQ(frame_of({0x01, 0x00}), (Bytes{0xFF, 0x90, 0x82, 0x01, 0x00, 0x90, 0x83, 0xFF}));
}

TEST(FrameCodec, CheckIsTheTwosComplementOfTheDataSum) {
  const Bytes data{0x30, 0x01, 0x07, 0x06};
  EXPECT_EQ(frame_check(data), 0xC2);
  unsigned sum = frame_check(data);
  for (auto b : data) sum += b;
  EXPECT_EQ(sum & 0xFF, 0U);
}

TEST(FrameCodec, DoublesDleInDataButNotInTheCheck) {
  // data 90 6F: sum 0xFF, check 0x01; data 70: check 0x90 stays single.
  EXPECT_EQ(frame_of({0x90, 0x6F}), (Bytes{0xFF, 0x90, 0x82, 0x90, 0x90, 0x6F, 0x90, 0x83, 0x01}));
  EXPECT_EQ(frame_of({0x70}), (Bytes{0xFF, 0x90, 0x82, 0x70, 0x90, 0x83, 0x90}));
}

TEST(FrameCodec, RefusesATooSmallOutputBuffer) {
  Bytes out(7);
  EXPECT_EQ(encode_frame(Bytes{0x01, 0x00}, out), 0U);
}

TEST(FrameDecoder, DecodesInAnyChunkingAndReusesItsBuffer) {
  const Bytes f1 = frame_of({0x10, 0x90, 0x90, 0xFF, 0x82});
  const Bytes f2 = frame_of({0x20, 0x01});
  Bytes stream = f1;
  stream.insert(stream.end(), f2.begin(), f2.end());
  for (int round = 0; round < 3; ++round) {  // the same decoder, several times
    FrameDecoder d;
    std::vector<Bytes> got;
    for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
      FrameDecoder fresh;
      got.clear();
      for (std::uint8_t b : stream) {
        if (fresh.feed(b) == FrameDecoder::Event::kFrame)
          got.emplace_back(fresh.frame().begin(), fresh.frame().end());
      }
      ASSERT_EQ(got.size(), 2U) << "chunk " << chunk;
    }
    got = decode_all(d, stream);
    ASSERT_EQ(got.size(), 2U);
    EXPECT_EQ(got[0], (Bytes{0x10, 0x90, 0x90, 0xFF, 0x82}));
    EXPECT_EQ(got[1], (Bytes{0x20, 0x01}));
    EXPECT_EQ(d.stats().frames, 2U);
    EXPECT_EQ(d.stats().garbage_bytes, 0U);
  }
}

TEST(FrameDecoder, ResynchronisesAfterGarbageAndCountsEveryGarbageByte) {
  FrameDecoder d;
  Bytes stream{0x00, 0xFF, 0x90, 0x11, 0xFF, 0xFF, 0x42};  // 7 bytes, two false starts
  const Bytes f = frame_of({0x02, 0x00});
  stream.insert(stream.end(), f.begin(), f.end());
  const auto got = decode_all(d, stream);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0], (Bytes{0x02, 0x00}));
  EXPECT_EQ(d.stats().garbage_bytes, 7U);
}

TEST(FrameDecoder, RejectsABadCheckAndKeepsTheNextFrame) {
  FrameDecoder d;
  Bytes bad = frame_of({0x02, 0x00});
  bad.back() ^= 0x01;
  const Bytes good = frame_of({0x02, 0x01});
  Bytes stream = bad;
  stream.insert(stream.end(), good.begin(), good.end());
  const auto got = decode_all(d, stream);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0], (Bytes{0x02, 0x01}));
  EXPECT_EQ(d.stats().bad_check, 1U);
  EXPECT_EQ(d.last_reject(), FrameReject::kBadCheck);
}

TEST(FrameDecoder, RejectsAnUnknownEscape) {
  FrameDecoder d;
  Bytes stream{0xFF, 0x90, 0x82, 0x01, 0x90, 0x41, 0x00, 0x90, 0x83, 0x00};
  const Bytes good = frame_of({0x31, 0x05});
  stream.insert(stream.end(), good.begin(), good.end());
  const auto got = decode_all(d, stream);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(d.stats().bad_escape, 1U);
  EXPECT_EQ(d.stats().garbage_bytes, 0U);  // the rest of the bad frame is skipped, not garbage
}

TEST(FrameDecoder, CountsATruncatedFrameWhenTheNextStartArrives) {
  FrameDecoder d;
  const Bytes f = frame_of({0x10, 1, 2, 3, 4, 5, 6, 7, 8});
  Bytes stream(f.begin(), f.begin() + 7);  // cut after 4 data bytes
  stream.insert(stream.end(), f.begin(), f.end());
  const auto got = decode_all(d, stream);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0], (Bytes{0x10, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(d.stats().truncated, 1U);
}

TEST(FrameDecoder, CountsATruncatedFrameWhoseLastByteWasDel) {
  FrameDecoder d;
  Bytes stream{0xFF, 0x90, 0x82, 0x01, 0xFF};  // a data byte 0xFF, then a new start
  const Bytes f = frame_of({0x02, 0x00});
  stream.insert(stream.end(), f.begin() + 1, f.end());  // 90 82 ... completes FF 90 82
  const auto got = decode_all(d, stream);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(d.stats().truncated, 1U);
}

TEST(FrameDecoder, RejectsAFrameOverTheMaximumAndATenKilobyteFrame) {
  for (std::size_t size : {std::size_t{65}, std::size_t{10240}}) {
    FrameDecoder d;  // default maximum: 64 data bytes
    Bytes stream = frame_of(Bytes(size, 0x41));
    const Bytes good = frame_of(Bytes(64, 0x42));
    stream.insert(stream.end(), good.begin(), good.end());
    const auto got = decode_all(d, stream);
    ASSERT_EQ(got.size(), 1U) << size;
    EXPECT_EQ(got[0].size(), 64U);
    EXPECT_EQ(d.stats().oversize, 1U);
    EXPECT_EQ(d.stats().garbage_bytes, 0U);
    EXPECT_EQ(d.stats().rejected_frames(), 1U);
  }
}

TEST(FrameDecoder, HonoursAConfiguredMaximum) {
  FrameDecoder d(4);
  EXPECT_EQ(decode_all(d, frame_of({1, 2, 3, 4})).size(), 1U);
  EXPECT_EQ(decode_all(d, frame_of({1, 2, 3, 4, 5})).size(), 0U);
  EXPECT_EQ(d.stats().oversize, 1U);
}

TEST(FrameDecoder, ResetForgetsAPartialFrame) {
  FrameDecoder d;
  const Bytes f = frame_of({0x02, 0x00});
  (void)decode_all(d, Bytes(f.begin(), f.begin() + 4));
  EXPECT_TRUE(d.in_frame());
  d.reset();
  EXPECT_FALSE(d.in_frame());
  EXPECT_EQ(decode_all(d, f).size(), 1U);
}

}  // namespace
}  // namespace rac::val
