// ALTER codec cost: encoding and framing a request/reply, and decoding + parsing one.
#include <benchmark/benchmark.h>

#include <array>

#include "io/val/alter_messages.hpp"
#include "io/val/frame_codec.hpp"

namespace {

using namespace rac::val;

const PathRequest kRequest{
    false, 0x90, 0x8F, kStatusMoving, {412.37, -144.9, 602.15, 179.5, -0.25, 90.0}};
const PathReply kReply{0x90, kFlagCommand, {0.39, -0.38, 0.41, 0.17, -0.21, 0.22}};

void BM_EncodeRequestFrame(benchmark::State& state) {
  std::array<std::uint8_t, kMaxFramedMessage> frame{};
  for (auto _ : state) {
    const EncodeResult r = encode_framed(kRequest, frame);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(frame);
  }
}
BENCHMARK(BM_EncodeRequestFrame);

void BM_EncodeReplyFrame(benchmark::State& state) {
  std::array<std::uint8_t, kMaxFramedMessage> frame{};
  for (auto _ : state) {
    const EncodeResult r = encode_framed(kReply, frame);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(frame);
  }
}
BENCHMARK(BM_EncodeReplyFrame);

template <typename M>
void decode_and_parse(benchmark::State& state, const M& message) {
  std::array<std::uint8_t, kMaxFramedMessage> frame{};
  const std::size_t n = encode_framed(message, frame).size;
  FrameDecoder decoder;
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) {
      if (decoder.feed(frame[i]) == FrameDecoder::Event::kFrame) {
        const ParseResult p = parse_message(decoder.frame());
        benchmark::DoNotOptimize(p);
      }
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * n));
}

void BM_DecodeParseRequest(benchmark::State& state) { decode_and_parse(state, kRequest); }
BENCHMARK(BM_DecodeParseRequest);
void BM_DecodeParseReply(benchmark::State& state) { decode_and_parse(state, kReply); }
BENCHMARK(BM_DecodeParseReply);

}  // namespace

BENCHMARK_MAIN();
