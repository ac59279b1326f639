// The simulators' socket cable (io/val/serial_line.hpp, SocketCable): the host opens it like a
// device, bytes pass unchanged both ways, a host that hangs up frees the cable for the next
// one (as a pty slave closed and opened again), the robot's end going away is the host's line
// break, and bad names are refused naming the device.
#include <gtest/gtest.h>
#include <poll.h>

#include <array>
#include <cstdint>
#include <string>

#include "io/val/link_timing.hpp"
#include "io/val/serial_line.hpp"
#include "io/val/val_error.hpp"

namespace rac::val {
namespace {

constexpr rt::Nanos kWait = rt::kNanosPerSecond;

std::string read_text(SerialLine& line, std::size_t n) {
  std::string got;
  std::array<std::uint8_t, 64> buf{};
  while (got.size() < n) {
    const IoResult r = line.read_some(buf, kWait);
    if (r.status != IoStatus::kOk)
      return got + "<" + std::to_string(static_cast<int>(r.status)) + ">";
    got.append(reinterpret_cast<const char*>(buf.data()), r.bytes);
  }
  return got;
}

void write_text(SerialLine& line, const std::string& s) {
  const IoResult w =
      line.write_all({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}, kWait);
  ASSERT_EQ(w.status, IoStatus::kOk);
  ASSERT_EQ(w.bytes, s.size());
}

TEST(SocketCable, BytesPassUnchangedBothWays) {
  SocketCable cable("test");
  ASSERT_EQ(cable.path().rfind("unix:@rac-test-", 0), 0u) << cable.path();
  SerialLine robot = cable.take_end();
  SerialLine host = SerialLine::open({cable.path(), kDefaultAlterBaud});
  const std::string all_bytes = [] {
    std::string s;
    for (int b = 0; b < 256; ++b) s.push_back(static_cast<char>(b));  // CR, LF, 0xFF, NUL...
    return s;
  }();
  write_text(host, all_bytes);
  EXPECT_EQ(read_text(robot, all_bytes.size()), all_bytes);
  write_text(robot, "reply\r\n");
  EXPECT_EQ(read_text(host, 7), "reply\r\n");
}

TEST(SocketCable, AHostThatHangsUpFreesTheCableForTheNext) {
  SocketCable cable("test");
  SerialLine robot = cable.take_end();
  {
    SerialLine first = SerialLine::open({cable.path(), kDefaultAlterBaud});
    write_text(first, "one");
    EXPECT_EQ(read_text(robot, 3), "one");
  }
  // The hang-up reads as silence on the robot's end, never as a broken line.
  std::array<std::uint8_t, 8> buf{};
  EXPECT_EQ(robot.read_some(buf, 10 * rt::kNanosPerMilli).status, IoStatus::kTimeout);
  EXPECT_TRUE(robot.is_open());
  SerialLine second = SerialLine::open({cable.path(), kDefaultAlterBaud});
  write_text(second, "two");
  EXPECT_EQ(read_text(robot, 3), "two");
  write_text(robot, "ok");
  EXPECT_EQ(read_text(second, 2), "ok");
}

TEST(SocketCable, TheRobotsEndClosingIsTheHostsLineBreak) {
  SocketCable cable("test");
  SerialLine robot = cable.take_end();
  SerialLine host = SerialLine::open({cable.path(), kDefaultAlterBaud});
  write_text(host, "x");
  EXPECT_EQ(read_text(robot, 1), "x");  // the robot's end has taken the connection
  robot.close();
  std::array<std::uint8_t, 8> buf{};
  EXPECT_EQ(host.read_some(buf, kWait).status, IoStatus::kClosed);
  const std::uint8_t byte = 1;
  EXPECT_EQ(host.write_all({&byte, 1}, kWait).status, IoStatus::kClosed);  // no SIGPIPE either
}

TEST(SocketCable, DiscardInputDropsWhatWaits) {
  SocketCable cable("test");
  SerialLine robot = cable.take_end();
  SerialLine host = SerialLine::open({cable.path(), kDefaultAlterBaud});
  write_text(robot, "stale");
  std::array<std::uint8_t, 8> buf{};
  ASSERT_EQ(host.read_some(buf, kWait).status, IoStatus::kOk);  // first chunk arrived
  write_text(robot, "more");
  // Wait until it is there, then drop it.
  pollfd p{host.native_handle(), POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 1000), 1);
  host.discard_input();
  EXPECT_EQ(host.read_some(buf, 0).status, IoStatus::kTimeout);
}

TEST(SocketCable, BadNamesAreRefusedNamingTheDevice) {
  try {
    (void)SerialLine::open({"unix:@rac-no-such-cable-here", kDefaultAlterBaud});
    FAIL() << "connected to a cable nobody made";
  } catch (const SerialError& e) {
    EXPECT_NE(std::string(e.what()).find("unix:@rac-no-such-cable-here"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW((void)SerialLine::open({"unix:@", kDefaultAlterBaud}), SerialError);
  EXPECT_THROW((void)SerialLine::open({"unix:@" + std::string(200, 'x'), kDefaultAlterBaud}),
               SerialError);
  SocketCable cable("test");
  (void)cable.take_end();
  EXPECT_THROW((void)cable.take_end(), SerialError);
}

}  // namespace
}  // namespace rac::val
