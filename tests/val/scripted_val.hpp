#pragma once
// A scripted VAL side for single-step tests of the ALTER scheduler: the test writes each
// robot message itself and reads the host's answer, over a real pty pair.
#include <gtest/gtest.h>

#include <array>
#include <optional>

#include "io/val/alter_messages.hpp"
#include "io/val/frame_codec.hpp"
#include "io/val/serial_line.hpp"

namespace rac::test {

class ScriptedVal {
 public:
  ScriptedVal()
      : robot_(pty_.take_master()), host_(val::SerialLine::open({pty_.slave_path(), 38400})) {}

  val::SerialLine& host_line() { return host_; }
  val::SerialLine& robot_line() { return robot_; }

  void send(const val::Message& m) {
    std::array<std::uint8_t, val::kMaxFramedMessage> frame{};
    const val::EncodeResult e = val::encode_framed(m, frame);
    ASSERT_TRUE(e.ok());
    send_raw({frame.data(), e.size});
  }
  void send_raw(std::span<const std::uint8_t> bytes) {
    ASSERT_EQ(robot_.write_all(bytes, rt::kNanosPerSecond).status, val::IoStatus::kOk);
  }

  /// The next message from the host, waiting up to 1 s; nullopt on timeout.
  std::optional<val::Message> receive() {
    std::array<std::uint8_t, 64> buf{};
    for (int tries = 0; tries < 100; ++tries) {
      const val::IoResult r = robot_.read_some(buf, 10 * rt::kNanosPerMilli);
      for (std::size_t i = 0; i < r.bytes; ++i) {
        if (decoder_.feed(buf[i]) == val::FrameDecoder::Event::kFrame) {
          const val::ParseResult p = val::parse_message(decoder_.frame());
          EXPECT_TRUE(p.ok()) << p.reason;
          return p.message;
        }
      }
    }
    return std::nullopt;
  }
  template <typename T>
  T receive_as() {
    const auto m = receive();
    EXPECT_TRUE(m.has_value());
    if (!m || !std::holds_alternative<T>(*m)) {
      ADD_FAILURE() << "expected another message, got " << (m ? val::message_name(*m) : "nothing");
      return T{};
    }
    return std::get<T>(*m);
  }
  [[nodiscard]] const val::FrameStats& decoder_stats() const { return decoder_.stats(); }

 private:
  val::PtyPair pty_;
  val::SerialLine robot_;
  val::SerialLine host_;
  val::FrameDecoder decoder_;
};

}  // namespace rac::test
