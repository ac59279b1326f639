#include <gtest/gtest.h>

#include <thread>

#include "rt/core/spsc_channel.hpp"

TEST(SpscChannel, FullChannelDropsAndCountsInsteadOfBlocking) {
  rac::rt::SpscChannel<int> ch(4);
  int pushed = 0;
  for (int i = 0; i < 100; ++i) pushed += ch.try_push(i) ? 1 : 0;
  EXPECT_GE(pushed, 4);
  EXPECT_EQ(ch.drops(), static_cast<std::uint64_t>(100 - pushed));
  for (int i = 0; i < pushed; ++i) EXPECT_EQ(ch.try_pop().value(), i);
  EXPECT_FALSE(ch.try_pop().has_value());
}

TEST(SpscChannel, AMillionItemsAcrossTwoThreadsArriveInOrder) {
  constexpr std::uint64_t kItems = 1'000'000;
  rac::rt::SpscChannel<std::uint64_t> ch(1024);
  std::uint64_t sent = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;) {
      if (ch.try_push(i)) {
        ++i;
        ++sent;
      } else {
        std::this_thread::yield();
      }
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t sum = 0;
  bool in_order = true;
  while (expected < kItems) {
    if (auto v = ch.try_pop()) {
      in_order = in_order && *v == expected;
      sum += *v;
      ++expected;
    }
  }
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_EQ(sent, kItems);
  EXPECT_EQ(sum, kItems * (kItems - 1) / 2);
  // Drops count failed attempts (the producer retried them), and nothing was lost.
  EXPECT_FALSE(ch.try_pop().has_value());
}
