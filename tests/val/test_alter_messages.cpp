// The ALTER message layout: golden bytes, round trips of every message, every malformed field.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <vector>

#include "io/val/alter_messages.hpp"
#include "io/val/frame_codec.hpp"

namespace rac::val {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes data_of(const Message& m) {
  Bytes out(kMaxMessageData);
  const EncodeResult r = encode_message(m, out);
  EXPECT_TRUE(r.ok()) << to_string(r.error);
  out.resize(r.size);
  return out;
}

Message round_trip(const Message& m) {
  const Bytes d = data_of(m);
  const ParseResult p = parse_message(d);
  EXPECT_TRUE(p.ok()) << p.reason;
  EXPECT_EQ(p.message.index(), m.index());
  return p.message;
}

TEST(AlterMessages, RequestHasTheDocumentedGoldenBytes) {
  const PathRequest req{false, 1, 0, kStatusMoving, {100.0, -50.0, 0.0, 180.0, -0.01, 0.0}};
  EXPECT_EQ(data_of(req), (Bytes{0x10, 0x01, 0x00, 0x01, 0x10, 0x27, 0x00, 0x78, 0xEC, 0xFF, 0x00,
                                 0x00, 0x00, 0x50, 0x46, 0xFF, 0xFF, 0x00, 0x00}));
  std::array<std::uint8_t, kMaxFramedMessage> frame{};
  const EncodeResult r = encode_framed(req, frame);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.size, kRequestData + kFrameOverhead);  // 25 bytes: no DLE to double
  EXPECT_EQ(frame[r.size - 1], 0xC0);
}

TEST(AlterMessages, ReplyHasTheDocumentedGoldenFrameWithDleDoubled) {
  const PathReply reply{0x90, kFlagCommand, {0.40, 0, 0, 0, 0, 0}};
  std::array<std::uint8_t, kMaxFramedMessage> frame{};
  const EncodeResult r = encode_framed(reply, frame);
  ASSERT_TRUE(r.ok());
  const Bytes expect{0xFF, 0x90, 0x82, 0x20, 0x90, 0x90, 0x01, 0x28, 0x00, 0x00, 0x00,
                     0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x90, 0x83, 0x27};
  EXPECT_EQ(Bytes(frame.begin(), frame.begin() + static_cast<long>(r.size)), expect);
}

TEST(AlterMessages, FramedSizesStayWithinTheWireBudget) {
  std::array<std::uint8_t, kMaxFramedMessage> frame{};
  EXPECT_LE(encode_framed(PathRequest{false, 7, 6, 0, {1, 2, 3, 4, 5, 6}}, frame).size, 26U);
  EXPECT_LE(encode_framed(PathReply{7, 0, {0.39, 0.37, -0.41, 0.16, 0.21, 0.22}}, frame).size, 22U);
}

TEST(AlterMessages, EveryMessageRoundTrips) {
  for (AlterMode mode : {AlterMode{AlterFrame::kWorld, Accumulation::kCumulative},
                         AlterMode{AlterFrame::kTool, Accumulation::kNonCumulative}}) {
    EXPECT_EQ(std::get<AlterStart>(round_trip(AlterStart{mode})).mode, mode);
    EXPECT_EQ(std::get<Ack>(round_trip(Ack{mode})).mode, mode);
  }
  for (bool repeated : {false, true}) {
    const PathRequest req{
        repeated, 255, 254, kStatusMask, {-83886.07, 83886.07, 12.34, -180, 179.99, 0.01}};
    const auto got = std::get<PathRequest>(round_trip(req));
    EXPECT_EQ(got.repeated, repeated);
    EXPECT_EQ(got.seq, 255);
    EXPECT_EQ(got.last_applied, 254);
    EXPECT_EQ(got.status, kStatusMask);
    EXPECT_NEAR(got.pose.x, req.pose.x, 1e-9);
    EXPECT_NEAR(got.pose.y, req.pose.y, 1e-9);
    EXPECT_NEAR(got.pose.z, req.pose.z, 1e-9);
    EXPECT_NEAR(got.pose.rx, req.pose.rx, 1e-9);
    EXPECT_NEAR(got.pose.ry, req.pose.ry, 1e-9);
    EXPECT_NEAR(got.pose.rz, req.pose.rz, 1e-9);
  }
  const PathReply reply{3, kFlagMask, {327.67, -327.67, 0.01, -0.01, 0.39, 0}};
  const auto got = std::get<PathReply>(round_trip(reply));
  EXPECT_EQ(got.seq, 3);
  EXPECT_EQ(got.flags, kFlagMask);
  const auto a = got.values.values(), b = reply.values.values();
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(a[i], b[i], 1e-9);
  for (int code = 1; code <= 6; ++code) {
    const Abort ab{static_cast<AbortCode>(code), 9, 8};
    const auto g = std::get<Abort>(round_trip(ab));
    EXPECT_EQ(g.code, ab.code);
    EXPECT_EQ(g.last_request, 9);
    EXPECT_EQ(g.last_applied, 8);
  }
  EXPECT_EQ(std::get<NoAlter>(round_trip(NoAlter{42})).last_applied, 42);
  for (int r = 1; r <= 3; ++r) {
    const auto reason = static_cast<HostExceptionReason>(r);
    EXPECT_EQ(std::get<HostException>(round_trip(HostException{reason})).reason, reason);
  }
}

TEST(AlterMessages, EncodingRefusesValuesItCannotCarry) {
  Bytes out(kMaxMessageData);
  EXPECT_EQ(encode_message(PathReply{1, 0, {327.68, 0, 0, 0, 0, 0}}, out).error,
            EncodeError::kValueOutOfRange);
  EXPECT_EQ(encode_message(PathReply{1, 0, {0, 0, 0, 0, 0, std::nan("")}}, out).error,
            EncodeError::kValueOutOfRange);
  EXPECT_EQ(encode_message(PathRequest{false, 1, 0, 0, {0, 0, 0, 180.01, 0, 0}}, out).error,
            EncodeError::kValueOutOfRange);
  EXPECT_EQ(encode_message(PathRequest{false, 1, 0, 0, {83886.08, 0, 0, 0, 0, 0}}, out).error,
            EncodeError::kValueOutOfRange);
  EXPECT_EQ(encode_message(PathReply{0, 0, {}}, out).error, EncodeError::kBadSequence);
  EXPECT_EQ(encode_message(PathRequest{false, 0, 0, 0, {}}, out).error, EncodeError::kBadSequence);
  Bytes tiny(3);
  EXPECT_EQ(encode_message(PathReply{1, 0, {}}, tiny).error, EncodeError::kBufferTooSmall);
}

struct Malformed {
  const char* name;
  Bytes data;
  ParseError error;
};

class MalformedMessage : public ::testing::TestWithParam<Malformed> {};

TEST_P(MalformedMessage, IsAnErrorWithAReason) {
  const ParseResult r = parse_message(GetParam().data);
  EXPECT_EQ(r.error, GetParam().error) << GetParam().name;
  EXPECT_FALSE(r.reason.empty());
  EXPECT_FALSE(r.ok());
}

Bytes request_with(std::size_t index, std::uint8_t value) {
  Bytes d = data_of(PathRequest{false, 1, 0, 0, {}});
  d[index] = value;
  return d;
}

INSTANTIATE_TEST_SUITE_P(
    EveryField, MalformedMessage,
    ::testing::Values(
        Malformed{"empty", {}, ParseError::kEmpty},
        Malformed{"unknown type", {0x55, 0x00}, ParseError::kUnknownType},
        Malformed{"start too short", {0x01}, ParseError::kBadLength},
        Malformed{"start too long", {0x01, 0x00, 0x00}, ParseError::kBadLength},
        Malformed{"start reserved mode bits", {0x01, 0x04}, ParseError::kBadMode},
        Malformed{"ack reserved mode bits", {0x02, 0x80}, ParseError::kBadMode},
        Malformed{"request short", {0x10, 0x01, 0x00}, ParseError::kBadLength},
        Malformed{"repeated request long", Bytes(20, 0x11), ParseError::kBadLength},
        Malformed{"request seq 0", request_with(1, 0x00), ParseError::kBadSequence},
        Malformed{"request reserved status", request_with(3, 0x08), ParseError::kBadStatus},
        Malformed{"request rx beyond 180", request_with(14, 0x47), ParseError::kAngleOutOfRange},
        Malformed{"request rz beyond -180", request_with(18, 0xB8), ParseError::kAngleOutOfRange},
        Malformed{"reply value -32768",
                  {0x20, 0x01, 0x00, 0, 0x80, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                  ParseError::kValueOutOfRange},
        Malformed{"request x -8388608", request_with(6, 0x80), ParseError::kValueOutOfRange},
        Malformed{"reply short", {0x20, 0x01, 0x00}, ParseError::kBadLength},
        Malformed{"reply seq 0",
                  {0x20, 0x00, 0x00, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                  ParseError::kBadSequence},
        Malformed{"reply reserved flags",
                  {0x20, 0x01, 0x08, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                  ParseError::kBadFlags},
        Malformed{"abort short", {0x30, 0x01}, ParseError::kBadLength},
        Malformed{"abort code 0", {0x30, 0x00, 0x01, 0x01}, ParseError::kBadAbortCode},
        Malformed{"abort code 7", {0x30, 0x07, 0x01, 0x01}, ParseError::kBadAbortCode},
        Malformed{"noalter long", {0x31, 0x01, 0x02}, ParseError::kBadLength},
        Malformed{"host exception reason 0", {0x40, 0x00}, ParseError::kBadReason},
        Malformed{"host exception reason 4", {0x40, 0x04}, ParseError::kBadReason},
        Malformed{"host exception short", {0x40}, ParseError::kBadLength}),
    [](const auto& info) {
      std::string n = info.param.name;
      for (char& c : n) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return n;
    });

TEST(AlterMessages, SequenceNumbersWrapFrom255To1) {
  EXPECT_EQ(next_seq(1), 2);
  EXPECT_EQ(next_seq(254), 255);
  EXPECT_EQ(next_seq(255), 1);
}

}  // namespace
}  // namespace rac::val
