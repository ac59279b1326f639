// libFuzzer target: the ALTER frame decoder and message parser on arbitrary bytes.
//
// Every byte stream must be consumed without a crash or sanitizer report; every frame the
// decoder delivers is parsed; every message that parses re-encodes to the same data bytes
// (the layout is a bijection on valid messages), and re-framing it decodes back to it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "io/val/alter_messages.hpp"
#include "io/val/frame_codec.hpp"

namespace {

void check_round_trip(std::span<const std::uint8_t> data) {
  const rac::val::ParseResult p = rac::val::parse_message(data);
  if (!p.ok()) {
    if (p.reason.empty()) std::abort();  // every error names its field
    return;
  }
  std::array<std::uint8_t, rac::val::kMaxMessageData> again{};
  const rac::val::EncodeResult e = rac::val::encode_message(p.message, again);
  if (!e.ok() || e.size != data.size() || std::memcmp(again.data(), data.data(), e.size) != 0)
    std::abort();
  std::array<std::uint8_t, rac::val::kMaxFramedMessage> frame{};
  const std::size_t n =
      rac::val::encode_frame(std::span<const std::uint8_t>(again.data(), e.size), frame);
  rac::val::FrameDecoder d;
  int frames = 0;
  for (std::size_t i = 0; i < n; ++i)
    frames += d.feed(frame[i]) == rac::val::FrameDecoder::Event::kFrame;
  if (frames != 1 || d.frame().size() != e.size) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  // First byte picks the decoder's maximum so short limits are exercised too.
  const std::size_t max_data = size > 0 ? 1 + bytes[0] % rac::val::kMaxFrameDataCapacity : 64;
  rac::val::FrameDecoder decoder(max_data);
  for (std::size_t i = 0; i < size; ++i) {
    if (decoder.feed(bytes[i]) == rac::val::FrameDecoder::Event::kFrame) {
      if (decoder.frame().size() > max_data) std::abort();
      check_round_trip(decoder.frame());
    }
  }
  check_round_trip({bytes, size});  // the parser alone on the raw input
  return 0;
}
