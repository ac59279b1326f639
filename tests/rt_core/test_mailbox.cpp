#include <gtest/gtest.h>

#include <thread>

#include "rt/core/mailbox.hpp"

namespace {
struct State {
  std::uint64_t seq;
  double values[6];
};
}  // namespace

TEST(Mailbox, ReadGivesInitialThenLatestValue) {
  rac::rt::Mailbox<int> box(-1);
  EXPECT_EQ(box.read(), -1);
  EXPECT_FALSE(box.has_new());
  box.publish(1);
  box.publish(2);
  EXPECT_TRUE(box.has_new());
  EXPECT_EQ(box.read(), 2);  // 1 was overwritten: latest value only
  EXPECT_FALSE(box.has_new());
  EXPECT_EQ(box.read(), 2);
  EXPECT_EQ(box.published(), 2u);
}

TEST(Mailbox, ReaderNeverSeesATornOrOlderValue) {
  rac::rt::Mailbox<State> box(State{0, {0, 0, 0, 0, 0, 0}});
  constexpr std::uint64_t kWrites = 200'000;
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kWrites; ++i) {
      State s{i, {}};
      for (double& v : s.values) v = static_cast<double>(i);
      box.publish(s);
    }
  });
  std::uint64_t last = 0;
  std::uint64_t torn = 0;
  std::uint64_t backwards = 0;
  while (last < kWrites) {
    const State& s = box.read();
    for (double v : s.values) torn += v != static_cast<double>(s.seq);
    backwards += s.seq < last;
    last = s.seq;
  }
  writer.join();
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
}
