#pragma once
// THE ALTER message layout: every byte of every message on the ALTER line is defined here,
// and only here (io/val/ALTER.md is the same contract in prose). Unimation's real layout is
// not public; swap this header and alter_messages.cpp to change it, nothing else depends on
// the byte positions.
//
// A message is the data field of one frame (io/val/frame_codec.hpp). Byte 0 is the message
// type; integers are little-endian two's complement. Fixed point:
//   pose position     int24, 0.01 mm  (range ±83 886.07 mm)
//   pose orientation  int16, 0.01 deg (accepted range ±180.00 deg)
//   reply values      int16, 0.01 mm and 0.01 deg (range ±327.67)
// Sequence numbers are uint8 1..255 and wrap from 255 to 1; 0 means "none" (no reply applied
// yet). Both sides extend them to 64 bits by counting.
//
//  type  name              dir   bytes  layout after the type byte
//  0x01  ALTER starting    R->H    2    mode
//  0x02  acknowledgement   H->R    2    mode (echo)
//  0x10  path request      R->H   19    seq, last_applied, status, x y z (i24), rx ry rz (i16)
//  0x11  repeated request  R->H   19    as 0x10, same seq as the request answered late
//  0x20  path reply        H->R   15    seq, flags, dx dy dz drx dry drz (i16)
//  0x30  abort             R->H    4    code, last request seq, last_applied
//  0x31  end of ALTER      R->H    2    last_applied                      (NOALTER)
//  0x40  host exception    H->R    2    reason                            (stop now)
//
// Framed sizes without DLE doubling: request 25 bytes, reply 21 bytes (see link_timing.hpp).
//
// Thread rule: pure functions, any thread. RT safe: no allocation, no throw; every malformed
// field is a returned ParseError with a static reason text.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <variant>

namespace rac::val {

enum class MessageType : std::uint8_t {
  kAlterStart = 0x01,
  kAck = 0x02,
  kPathRequest = 0x10,
  kRepeatedRequest = 0x11,
  kPathReply = 0x20,
  kAbort = 0x30,
  kNoAlter = 0x31,
  kHostException = 0x40,
};

/// ALTER mode byte: bit 0 frame (0 world, 1 tool), bit 1 accumulation (0 cumulative: each
/// reply is an increment; 1 non-cumulative: each reply is the total offset from the nominal
/// path). Bits 2..7 must be 0.
enum class AlterFrame : std::uint8_t { kWorld = 0, kTool = 1 };
enum class Accumulation : std::uint8_t { kCumulative = 0, kNonCumulative = 1 };
struct AlterMode {
  AlterFrame frame = AlterFrame::kWorld;
  Accumulation accumulation = Accumulation::kCumulative;
  friend bool operator==(const AlterMode&, const AlterMode&) = default;
};

/// Abort codes (robot -> host). VAL cannot recover the link after any of them.
enum class AbortCode : std::uint8_t {
  kReplyTimeout = 1,     // two consecutive late (or missing) replies
  kBadFrame = 2,         // VAL could not decode the host's replies
  kValueOutOfRange = 3,  // a reply value beyond VAL's per-cycle limit
  kProgramStopped = 4,   // the program stopped (ABORT, error)
  kJointMotion = 5,      // the program attempted a joint-interpolated motion
  kEStop = 6,            // emergency stop
};

/// Host exception reasons (host -> robot): VAL stops the program at once.
enum class HostExceptionReason : std::uint8_t {
  kSafeState = 1,     // the cell entered its safe state
  kOperatorStop = 2,  // the operator asked to stop
  kHostFault = 3,     // an internal host error
};

/// Request status bits. Bits 3..7 must be 0.
constexpr std::uint8_t kStatusMoving = 0x01;    // the arm is moving under ALTER
constexpr std::uint8_t kStatusLastLate = 0x02;  // the previous reply was late or missing
constexpr std::uint8_t kStatusLastBad = 0x04;   // the previous reply's frame was rejected
constexpr std::uint8_t kStatusMask = 0x07;

/// Reply flag bits. Bits 3..7 must be 0.
constexpr std::uint8_t kFlagCommand = 0x01;    // carries a motion command (else: no command)
constexpr std::uint8_t kFlagClamped = 0x02;    // the host clamped the command to its limits
constexpr std::uint8_t kFlagSafeState = 0x04;  // the host is in its safe state (values zero)
constexpr std::uint8_t kFlagMask = 0x07;

/// End-effector pose [mm] and [deg] (orientation angles about world X, Y, Z).
struct Pose {
  double x = 0, y = 0, z = 0;
  double rx = 0, ry = 0, rz = 0;
  friend bool operator==(const Pose&, const Pose&) = default;
};

/// One ALTER increment (cumulative mode) or total offset (non-cumulative) [mm], [deg].
struct Increment {
  double dx = 0, dy = 0, dz = 0;
  double drx = 0, dry = 0, drz = 0;
  friend bool operator==(const Increment&, const Increment&) = default;
  [[nodiscard]] std::array<double, 6> values() const noexcept {
    return {dx, dy, dz, drx, dry, drz};
  }
  [[nodiscard]] static Increment from(const std::array<double, 6>& v) noexcept {
    return {v[0], v[1], v[2], v[3], v[4], v[5]};
  }
  [[nodiscard]] bool is_zero() const noexcept {
    return dx == 0 && dy == 0 && dz == 0 && drx == 0 && dry == 0 && drz == 0;
  }
};

struct AlterStart {
  AlterMode mode;
};
struct Ack {
  AlterMode mode;
};
struct PathRequest {
  bool repeated = false;          // type 0x11
  std::uint8_t seq = 1;           // 1..255
  std::uint8_t last_applied = 0;  // seq of the last reply applied, 0 = none
  std::uint8_t status = 0;        // kStatus* bits
  Pose pose;
};
struct PathReply {
  std::uint8_t seq = 1;    // the request's seq
  std::uint8_t flags = 0;  // kFlag* bits
  Increment values;
};
struct Abort {
  AbortCode code = AbortCode::kReplyTimeout;
  std::uint8_t last_request = 0;
  std::uint8_t last_applied = 0;
};
struct NoAlter {
  std::uint8_t last_applied = 0;
};
struct HostException {
  HostExceptionReason reason = HostExceptionReason::kSafeState;
};

using Message =
    std::variant<AlterStart, Ack, PathRequest, PathReply, Abort, NoAlter, HostException>;

/// Data lengths [bytes] (the type byte included).
constexpr std::size_t kRequestData = 19;
constexpr std::size_t kReplyData = 15;
constexpr std::size_t kMaxMessageData = 19;

/// Fixed-point scales and the largest magnitudes each field can carry.
constexpr double kPoseLinearLsb = 0.01;  // [mm]
constexpr double kAngleLsb = 0.01;       // [deg]
constexpr double kReplyLsb = 0.01;       // [mm] and [deg]
constexpr double kMaxPoseLinear = 83886.07;
constexpr double kMaxPoseAngle = 180.0;
constexpr double kMaxReplyValue = 327.67;

/// Next sequence number after `seq` (255 wraps to 1; 0 is never used).
[[nodiscard]] constexpr std::uint8_t next_seq(std::uint8_t seq) noexcept {
  return seq >= 255 ? 1 : static_cast<std::uint8_t>(seq + 1);
}

enum class ParseError : std::uint8_t {
  kNone = 0,
  kEmpty,            // no data bytes
  kUnknownType,      // byte 0 is no MessageType
  kBadLength,        // wrong data length for the type
  kBadMode,          // reserved mode bits set
  kBadSequence,      // seq 0 where 1..255 is required
  kBadStatus,        // reserved status bits set
  kBadFlags,         // reserved flag bits set
  kBadAbortCode,     // unknown abort code
  kBadReason,        // unknown host exception reason
  kAngleOutOfRange,  // pose angle beyond ±180 deg
  kValueOutOfRange,  // the most negative integer (-32768, -8388608): outside the symmetric range
};

struct ParseResult {
  Message message;
  ParseError error = ParseError::kNone;
  std::string_view reason;  // static text naming the field; empty when ok
  [[nodiscard]] bool ok() const noexcept { return error == ParseError::kNone; }
};

/// Decodes one frame's data. RT safe.
[[nodiscard]] ParseResult parse_message(std::span<const std::uint8_t> data) noexcept;

enum class EncodeError : std::uint8_t {
  kNone = 0,
  kBufferTooSmall,
  kValueOutOfRange,  // a value beyond its field's range (the caller must clamp first)
  kBadSequence,      // seq 0 where 1..255 is required
};
struct EncodeResult {
  std::size_t size = 0;  // bytes written
  EncodeError error = EncodeError::kNone;
  [[nodiscard]] bool ok() const noexcept { return error == EncodeError::kNone; }
};

/// Encodes a message's data field (no framing) into `data`. RT safe.
[[nodiscard]] EncodeResult encode_message(const Message& message,
                                          std::span<std::uint8_t> data) noexcept;
/// Encodes and frames a message into `frame` (room for kFrameOverhead + 2*kMaxMessageData). RT
/// safe.
[[nodiscard]] EncodeResult encode_framed(const Message& message,
                                         std::span<std::uint8_t> frame) noexcept;

/// Largest framed message, with every data byte doubled [bytes].
constexpr std::size_t kMaxFramedMessage = 6 + 2 * kMaxMessageData;

[[nodiscard]] std::string_view to_string(AbortCode code) noexcept;
[[nodiscard]] std::string_view to_string(ParseError error) noexcept;
[[nodiscard]] std::string_view to_string(EncodeError error) noexcept;
[[nodiscard]] std::string_view to_string(HostExceptionReason reason) noexcept;
[[nodiscard]] std::string_view message_name(const Message& message) noexcept;

}  // namespace rac::val
