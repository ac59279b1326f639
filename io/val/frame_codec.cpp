#include "io/val/frame_codec.hpp"

#include <algorithm>

namespace rac::val {

std::uint8_t frame_check(std::span<const std::uint8_t> data) noexcept {
  unsigned sum = 0;
  for (std::uint8_t b : data) sum += b;
  return static_cast<std::uint8_t>(0x100U - (sum & 0xFFU));
}

std::size_t framed_size(std::span<const std::uint8_t> data) noexcept {
  return kFrameOverhead + data.size() +
         static_cast<std::size_t>(std::count(data.begin(), data.end(), kDle));
}

std::size_t encode_frame(std::span<const std::uint8_t> data, std::span<std::uint8_t> out) noexcept {
  const std::size_t need = framed_size(data);
  if (out.size() < need) return 0;
  std::size_t n = 0;
  out[n++] = kDel;
  out[n++] = kDle;
  out[n++] = kStx;
  for (std::uint8_t b : data) {
    out[n++] = b;
    if (b == kDle) out[n++] = kDle;
  }
  out[n++] = kDle;
  out[n++] = kEtx;
  out[n++] = frame_check(data);
  return n;
}

FrameDecoder::FrameDecoder(std::size_t max_data) noexcept
    : max_data_(std::clamp<std::size_t>(max_data, 1, kMaxFrameDataCapacity)) {}

void FrameDecoder::reset() noexcept {
  state_ = State::kHunt;
  length_ = 0;
  start_match_ = 0;
}

FrameDecoder::Event FrameDecoder::reject(FrameReject why, State next) noexcept {
  last_reject_ = why;
  switch (why) {
    case FrameReject::kGarbage:
      ++stats_.garbage_bytes;
      break;
    case FrameReject::kBadCheck:
      ++stats_.bad_check;
      break;
    case FrameReject::kBadEscape:
      ++stats_.bad_escape;
      break;
    case FrameReject::kOversize:
      ++stats_.oversize;
      break;
    case FrameReject::kTruncated:
      ++stats_.truncated;
      break;
  }
  state_ = next;
  length_ = 0;
  start_match_ = 0;
  return Event::kRejected;
}

// Between frames (kHunt) and while skipping a rejected frame (kSkip): match FF 90 82.
// Bytes that can no longer be part of a start are garbage when hunting, and part of the
// already-counted rejected frame when skipping.
void FrameDecoder::track_start(std::uint8_t byte) noexcept {
  const std::uint8_t before = start_match_;
  std::uint8_t after = 0;
  if (byte == kDel) {
    after = 1;
  } else if (before == 1 && byte == kDle) {
    after = 2;
  } else if (before == 2 && byte == kStx) {
    after = 3;
  }
  if (after == 3) {
    state_ = State::kData;
    length_ = 0;
    start_match_ = 0;
    return;
  }
  const unsigned released = before + 1U - after;
  if (state_ == State::kHunt) stats_.garbage_bytes += released;
  start_match_ = after;
}

FrameDecoder::Event FrameDecoder::feed(std::uint8_t byte) noexcept {
  switch (state_) {
    case State::kHunt:
    case State::kSkip:
      track_start(byte);
      return Event::kNone;
    case State::kData:
      if (byte == kDle) {
        state_ = State::kDataDle;
        return Event::kNone;
      }
      if (length_ == max_data_) return reject(FrameReject::kOversize, State::kSkip);
      data_[length_++] = byte;
      return Event::kNone;
    case State::kDataDle:
      if (byte == kDle) {
        if (length_ == max_data_) return reject(FrameReject::kOversize, State::kSkip);
        data_[length_++] = kDle;
        state_ = State::kData;
        return Event::kNone;
      }
      if (byte == kEtx) {
        state_ = State::kCheck;
        return Event::kNone;
      }
      if (byte == kStx && length_ > 0 && data_[length_ - 1] == kDel) {
        // FF 90 82 cannot occur inside stuffed data: a new frame started, this one is cut.
        const Event e = reject(FrameReject::kTruncated, State::kData);
        length_ = 0;
        return e;
      }
      {
        const Event e = reject(FrameReject::kBadEscape, State::kSkip);
        track_start(byte);
        return e;
      }
    case State::kCheck: {
      state_ = State::kHunt;
      if (byte != frame_check(frame())) return reject(FrameReject::kBadCheck, State::kHunt);
      ++stats_.frames;
      return Event::kFrame;
    }
  }
  return Event::kNone;
}

}  // namespace rac::val
