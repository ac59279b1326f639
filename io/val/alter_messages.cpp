#include "io/val/alter_messages.hpp"

#include <cmath>

#include "io/val/frame_codec.hpp"

namespace rac::val {
namespace {

// ---- little-endian field writers (bounds are checked once per message by the caller) ----

class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> out) noexcept : out_(out) {}
  void u8(std::uint8_t v) noexcept { out_[n_++] = v; }
  void i16(std::int32_t v) noexcept {
    u8(static_cast<std::uint8_t>(v & 0xFF));
    u8(static_cast<std::uint8_t>((v >> 8) & 0xFF));
  }
  void i24(std::int32_t v) noexcept {
    i16(v);
    u8(static_cast<std::uint8_t>((v >> 16) & 0xFF));
  }
  [[nodiscard]] std::size_t size() const noexcept { return n_; }

 private:
  std::span<std::uint8_t> out_;
  std::size_t n_ = 0;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) noexcept : in_(in) {}
  std::uint8_t u8() noexcept { return in_[n_++]; }
  std::int32_t i16() noexcept {
    const auto lo = static_cast<std::uint32_t>(u8());
    const auto hi = static_cast<std::uint32_t>(u8());
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(lo | (hi << 8)));
  }
  std::int32_t i24() noexcept {
    const auto lo = static_cast<std::uint32_t>(static_cast<std::uint16_t>(i16()));
    const auto hi = static_cast<std::uint32_t>(u8());
    std::uint32_t v = lo | (hi << 16);
    if ((v & 0x800000U) != 0) v |= 0xFF000000U;  // sign-extend
    return static_cast<std::int32_t>(v);
  }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t n_ = 0;
};

// Rounds value/lsb to an integer; false when it does not fit in ±limit counts.
bool to_fixed(double value, double lsb, std::int32_t limit, std::int32_t& out) noexcept {
  if (!std::isfinite(value)) return false;
  const double counts = std::round(value / lsb);
  if (counts > limit || counts < -limit) return false;
  out = static_cast<std::int32_t>(counts);
  return true;
}

constexpr std::int32_t kI16Limit = 32767;
constexpr std::int32_t kI24Limit = 8388607;
constexpr std::int32_t kAngleLimit = 18000;  // ±180.00 deg

std::uint8_t mode_byte(AlterMode m) noexcept {
  return static_cast<std::uint8_t>(static_cast<unsigned>(m.frame) |
                                   (static_cast<unsigned>(m.accumulation) << 1));
}

struct Encoder {
  std::span<std::uint8_t> out;

  EncodeResult fits(std::size_t n) const noexcept {
    return out.size() < n ? EncodeResult{0, EncodeError::kBufferTooSmall}
                          : EncodeResult{n, EncodeError::kNone};
  }
  EncodeResult two(MessageType t, std::uint8_t b) const noexcept {
    const EncodeResult r = fits(2);
    if (!r.ok()) return r;
    out[0] = static_cast<std::uint8_t>(t);
    out[1] = b;
    return r;
  }
  EncodeResult operator()(const AlterStart& m) const noexcept {
    return two(MessageType::kAlterStart, mode_byte(m.mode));
  }
  EncodeResult operator()(const Ack& m) const noexcept {
    return two(MessageType::kAck, mode_byte(m.mode));
  }
  EncodeResult operator()(const NoAlter& m) const noexcept {
    return two(MessageType::kNoAlter, m.last_applied);
  }
  EncodeResult operator()(const HostException& m) const noexcept {
    return two(MessageType::kHostException, static_cast<std::uint8_t>(m.reason));
  }
  EncodeResult operator()(const Abort& m) const noexcept {
    const EncodeResult r = fits(4);
    if (!r.ok()) return r;
    Writer w(out);
    w.u8(static_cast<std::uint8_t>(MessageType::kAbort));
    w.u8(static_cast<std::uint8_t>(m.code));
    w.u8(m.last_request);
    w.u8(m.last_applied);
    return r;
  }
  EncodeResult operator()(const PathRequest& m) const noexcept {
    const EncodeResult r = fits(kRequestData);
    if (!r.ok()) return r;
    if (m.seq == 0) return {0, EncodeError::kBadSequence};
    std::int32_t lin[3];
    std::int32_t ang[3];
    const double l[3] = {m.pose.x, m.pose.y, m.pose.z};
    const double a[3] = {m.pose.rx, m.pose.ry, m.pose.rz};
    for (int i = 0; i < 3; ++i) {
      if (!to_fixed(l[i], kPoseLinearLsb, kI24Limit, lin[i]) ||
          !to_fixed(a[i], kAngleLsb, kAngleLimit, ang[i])) {
        return {0, EncodeError::kValueOutOfRange};
      }
    }
    Writer w(out);
    w.u8(static_cast<std::uint8_t>(m.repeated ? MessageType::kRepeatedRequest
                                              : MessageType::kPathRequest));
    w.u8(m.seq);
    w.u8(m.last_applied);
    w.u8(m.status);
    for (std::int32_t v : lin) w.i24(v);
    for (std::int32_t v : ang) w.i16(v);
    return r;
  }
  EncodeResult operator()(const PathReply& m) const noexcept {
    const EncodeResult r = fits(kReplyData);
    if (!r.ok()) return r;
    if (m.seq == 0) return {0, EncodeError::kBadSequence};
    std::int32_t v[6];
    const auto values = m.values.values();
    for (int i = 0; i < 6; ++i) {
      if (!to_fixed(values[static_cast<std::size_t>(i)], kReplyLsb, kI16Limit, v[i])) {
        return {0, EncodeError::kValueOutOfRange};
      }
    }
    Writer w(out);
    w.u8(static_cast<std::uint8_t>(MessageType::kPathReply));
    w.u8(m.seq);
    w.u8(m.flags);
    for (std::int32_t x : v) w.i16(x);
    return r;
  }
};

ParseResult fail(ParseError e, std::string_view why) noexcept {
  ParseResult r;
  r.error = e;
  r.reason = why;
  return r;
}
ParseResult good(Message m) noexcept {
  ParseResult r;
  r.message = m;
  return r;
}

bool parse_mode(std::uint8_t b, AlterMode& m) noexcept {
  if ((b & ~0x03U) != 0) return false;
  m.frame = static_cast<AlterFrame>(b & 0x01U);
  m.accumulation = static_cast<Accumulation>((b >> 1) & 0x01U);
  return true;
}

ParseResult parse_request(std::span<const std::uint8_t> d, bool repeated) noexcept {
  if (d.size() != kRequestData)
    return fail(ParseError::kBadLength, "path request: length is not 19 bytes");
  Reader r(d.subspan(1));
  PathRequest m;
  m.repeated = repeated;
  m.seq = r.u8();
  m.last_applied = r.u8();
  m.status = r.u8();
  if (m.seq == 0) return fail(ParseError::kBadSequence, "path request: seq is 0 (must be 1..255)");
  if ((m.status & ~kStatusMask) != 0)
    return fail(ParseError::kBadStatus, "path request: reserved status bits set");
  const std::int32_t lin[3] = {r.i24(), r.i24(), r.i24()};
  for (std::int32_t v : lin) {
    if (v < -kI24Limit)
      return fail(ParseError::kValueOutOfRange, "path request: position beyond +-83886.07 mm");
  }
  m.pose.x = lin[0] * kPoseLinearLsb;
  m.pose.y = lin[1] * kPoseLinearLsb;
  m.pose.z = lin[2] * kPoseLinearLsb;
  const std::int32_t a[3] = {r.i16(), r.i16(), r.i16()};
  for (std::int32_t v : a) {
    if (v > kAngleLimit || v < -kAngleLimit) {
      return fail(ParseError::kAngleOutOfRange, "path request: pose angle beyond +-180 deg");
    }
  }
  m.pose.rx = a[0] * kAngleLsb;
  m.pose.ry = a[1] * kAngleLsb;
  m.pose.rz = a[2] * kAngleLsb;
  return good(m);
}

ParseResult parse_reply(std::span<const std::uint8_t> d) noexcept {
  if (d.size() != kReplyData)
    return fail(ParseError::kBadLength, "path reply: length is not 15 bytes");
  Reader r(d.subspan(1));
  PathReply m;
  m.seq = r.u8();
  m.flags = r.u8();
  if (m.seq == 0) return fail(ParseError::kBadSequence, "path reply: seq is 0 (must be 1..255)");
  if ((m.flags & ~kFlagMask) != 0)
    return fail(ParseError::kBadFlags, "path reply: reserved flag bits set");
  std::array<double, 6> v{};
  for (double& x : v) {
    const std::int32_t counts = r.i16();
    if (counts < -kI16Limit)
      return fail(ParseError::kValueOutOfRange, "path reply: value beyond +-327.67");
    x = counts * kReplyLsb;
  }
  m.values = Increment::from(v);
  return good(m);
}

ParseResult parse_abort(std::span<const std::uint8_t> d) noexcept {
  if (d.size() != 4) return fail(ParseError::kBadLength, "abort: length is not 4 bytes");
  const std::uint8_t code = d[1];
  if (code < 1 || code > 6) return fail(ParseError::kBadAbortCode, "abort: unknown error code");
  return good(Abort{static_cast<AbortCode>(code), d[2], d[3]});
}

}  // namespace

EncodeResult encode_message(const Message& message, std::span<std::uint8_t> data) noexcept {
  return std::visit(Encoder{data}, message);
}

EncodeResult encode_framed(const Message& message, std::span<std::uint8_t> frame) noexcept {
  std::array<std::uint8_t, kMaxMessageData> data{};
  const EncodeResult r = encode_message(message, data);
  if (!r.ok()) return r;
  const std::size_t n = encode_frame(std::span<const std::uint8_t>(data.data(), r.size), frame);
  if (n == 0) return {0, EncodeError::kBufferTooSmall};
  return {n, EncodeError::kNone};
}

ParseResult parse_message(std::span<const std::uint8_t> d) noexcept {
  if (d.empty()) return fail(ParseError::kEmpty, "message: no data bytes");
  AlterMode mode;
  switch (static_cast<MessageType>(d[0])) {
    case MessageType::kAlterStart:
    case MessageType::kAck:
      if (d.size() != 2)
        return fail(ParseError::kBadLength, "ALTER start/ack: length is not 2 bytes");
      if (!parse_mode(d[1], mode))
        return fail(ParseError::kBadMode, "ALTER start/ack: reserved mode bits set");
      if (d[0] == static_cast<std::uint8_t>(MessageType::kAck)) return good(Ack{mode});
      return good(AlterStart{mode});
    case MessageType::kPathRequest:
      return parse_request(d, false);
    case MessageType::kRepeatedRequest:
      return parse_request(d, true);
    case MessageType::kPathReply:
      return parse_reply(d);
    case MessageType::kAbort:
      return parse_abort(d);
    case MessageType::kNoAlter:
      if (d.size() != 2) return fail(ParseError::kBadLength, "NOALTER: length is not 2 bytes");
      return good(NoAlter{d[1]});
    case MessageType::kHostException:
      if (d.size() != 2)
        return fail(ParseError::kBadLength, "host exception: length is not 2 bytes");
      if (d[1] < 1 || d[1] > 3)
        return fail(ParseError::kBadReason, "host exception: unknown reason");
      return good(HostException{static_cast<HostExceptionReason>(d[1])});
  }
  return fail(ParseError::kUnknownType, "message: unknown type byte");
}

std::string_view to_string(AbortCode code) noexcept {
  switch (code) {
    case AbortCode::kReplyTimeout:
      return "reply timeout";
    case AbortCode::kBadFrame:
      return "bad frame";
    case AbortCode::kValueOutOfRange:
      return "value out of range";
    case AbortCode::kProgramStopped:
      return "program stopped";
    case AbortCode::kJointMotion:
      return "joint motion attempted";
    case AbortCode::kEStop:
      return "e-stop";
  }
  return "unknown abort code";
}

std::string_view to_string(ParseError e) noexcept {
  switch (e) {
    case ParseError::kNone:
      return "ok";
    case ParseError::kEmpty:
      return "empty";
    case ParseError::kUnknownType:
      return "unknown type";
    case ParseError::kBadLength:
      return "bad length";
    case ParseError::kBadMode:
      return "bad mode";
    case ParseError::kBadSequence:
      return "bad sequence number";
    case ParseError::kBadStatus:
      return "bad status bits";
    case ParseError::kBadFlags:
      return "bad flag bits";
    case ParseError::kBadAbortCode:
      return "bad abort code";
    case ParseError::kBadReason:
      return "bad host exception reason";
    case ParseError::kAngleOutOfRange:
      return "angle out of range";
    case ParseError::kValueOutOfRange:
      return "value out of range";
  }
  return "unknown parse error";
}

std::string_view to_string(EncodeError e) noexcept {
  switch (e) {
    case EncodeError::kNone:
      return "ok";
    case EncodeError::kBufferTooSmall:
      return "buffer too small";
    case EncodeError::kValueOutOfRange:
      return "value out of range";
    case EncodeError::kBadSequence:
      return "bad sequence number";
  }
  return "unknown encode error";
}

std::string_view to_string(HostExceptionReason r) noexcept {
  switch (r) {
    case HostExceptionReason::kSafeState:
      return "safe state";
    case HostExceptionReason::kOperatorStop:
      return "operator stop";
    case HostExceptionReason::kHostFault:
      return "host fault";
  }
  return "unknown reason";
}

std::string_view message_name(const Message& m) noexcept {
  static constexpr std::string_view kNames[] = {
      "ALTER start", "ack", "path request", "path reply", "abort", "NOALTER", "host exception"};
  return kNames[m.index()];
}

}  // namespace rac::val
