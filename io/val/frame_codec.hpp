#pragma once
// ALTER-line framing: DEL DLE STX <data, DLE doubled> DLE ETX <check>.
//
//   FF 90 82  d0 d1 ... dn  90 83  ck      ck = -(d0 + d1 + ... + dn) mod 256
//
// The check is the two's complement of the sum of the unstuffed data bytes, so the data
// bytes plus the check sum to 0 mod 256. A data byte equal to DLE (0x90) is sent as 90 90.
// The check byte itself is not stuffed (it follows the ETX, where no escape is looked for).
//
// The encoder writes into a caller's buffer; the decoder owns a fixed buffer. Neither
// allocates or throws: both are used on the ALTER thread (see io/val/ALTER.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace rac::val {

constexpr std::uint8_t kDel = 0xFF;
constexpr std::uint8_t kDle = 0x90;
constexpr std::uint8_t kStx = 0x82;
constexpr std::uint8_t kEtx = 0x83;

/// Bytes of framing around the data: FF 90 82 ... 90 83 ck.
constexpr std::size_t kFrameOverhead = 6;
/// The decoder's default and largest data length [bytes].
constexpr std::size_t kDefaultMaxFrameData = 64;
constexpr std::size_t kMaxFrameDataCapacity = 255;

/// Two's complement of the byte sum: the check byte of `data`.
[[nodiscard]] std::uint8_t frame_check(std::span<const std::uint8_t> data) noexcept;

/// Framed size of `data`, counting DLE doubling [bytes].
[[nodiscard]] std::size_t framed_size(std::span<const std::uint8_t> data) noexcept;

/// Frames `data` into `out`. RT safe. @return bytes written, or 0 when `out` is too small.
[[nodiscard]] std::size_t encode_frame(std::span<const std::uint8_t> data,
                                       std::span<std::uint8_t> out) noexcept;

/// Why the decoder threw bytes away. Each kind has its own counter.
enum class FrameReject : std::uint8_t {
  kGarbage,    // bytes outside any frame (counted per byte)
  kBadCheck,   // a complete frame whose check byte is wrong
  kBadEscape,  // DLE followed by something other than DLE or ETX inside a frame
  kOversize,   // more data bytes than the maximum; the rest is skipped to the next start
  kTruncated,  // a new start (FF 90 82) arrived before the current frame ended
};
constexpr int kFrameRejectKinds = 5;

/// Counters of the decoder. Plain integers: the decoder belongs to one thread; copy them out
/// (FrameStats is trivially copyable) to publish them through a Mailbox.
struct FrameStats {
  std::uint64_t frames = 0;  // good frames delivered
  std::uint64_t garbage_bytes = 0;
  std::uint64_t bad_check = 0;
  std::uint64_t bad_escape = 0;
  std::uint64_t oversize = 0;
  std::uint64_t truncated = 0;
  /// Rejected frames of every kind (garbage bytes are not frames and are not included).
  [[nodiscard]] std::uint64_t rejected_frames() const noexcept {
    return bad_check + bad_escape + oversize + truncated;
  }
};

/// Streaming decoder: bytes in any chunking, resynchronising on the next FF 90 82.
///
/// Thread rule: one thread. RT safe: no allocation (the data buffer is a member), no throw.
class FrameDecoder {
 public:
  /// @param max_data  largest accepted data length [bytes], 1..kMaxFrameDataCapacity (clamped)
  explicit FrameDecoder(std::size_t max_data = kDefaultMaxFrameData) noexcept;

  /// Result of feeding one byte.
  enum class Event : std::uint8_t { kNone, kFrame, kRejected };

  /// Feeds one byte. On kFrame, frame() holds the data until the next feed().
  /// On kRejected, last_reject() says why (kGarbage is counted but reported as kNone).
  Event feed(std::uint8_t byte) noexcept;

  /// Data of the frame just completed (valid after feed() returned kFrame, until next feed).
  [[nodiscard]] std::span<const std::uint8_t> frame() const noexcept {
    return {data_.data(), length_};
  }
  [[nodiscard]] FrameReject last_reject() const noexcept { return last_reject_; }
  [[nodiscard]] const FrameStats& stats() const noexcept { return stats_; }
  /// True while inside a frame (a start seen, the end not yet).
  [[nodiscard]] bool in_frame() const noexcept { return state_ != State::kHunt; }
  /// Forgets a partial frame (e.g. after the line was reopened); counters stay.
  void reset() noexcept;

 private:
  enum class State : std::uint8_t { kHunt, kData, kDataDle, kCheck, kSkip };
  Event reject(FrameReject why, State next) noexcept;
  void track_start(std::uint8_t byte) noexcept;

  std::array<std::uint8_t, kMaxFrameDataCapacity> data_{};
  std::size_t max_data_;
  std::size_t length_ = 0;
  State state_ = State::kHunt;
  std::uint8_t start_match_ = 0;  // how much of FF 90 82 the recent bytes matched
  FrameReject last_reject_ = FrameReject::kGarbage;
  FrameStats stats_;
};

}  // namespace rac::val
