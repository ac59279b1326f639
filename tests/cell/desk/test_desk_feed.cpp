// The desk's parts that need no socket: the feed's decimation (min/max per bucket, so a spike
// survives; no allocation on the drain thread's call), the listen address and the token rules.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/desk/desk_endpoint.hpp"
#include "rt/cell/desk/desk_feed.hpp"
#include "rt/cell/desk/desk_protocol.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using namespace rac::cell::desk;
using rac::cell::WrenchSample;

WrenchSample sample(std::uint64_t seq, double fz) {
  WrenchSample s;
  s.seq = seq;
  s.t = static_cast<rac::rt::Nanos>(seq) * 125'000;  // 8 kHz
  s.w = {0, 0, fz, 0, 0, 0};
  return s;
}

TEST(DeskFeed, DecimatesEightKilohertzToOneBucketPerTenMillisecondsKeepingASpike) {
  DeskFeed feed;
  for (std::uint64_t i = 0; i < 8000; ++i) feed.on_sample(sample(i, i == 4321 ? 14.5 : -1.0));
  std::vector<WrenchBucket> out(200);
  const std::size_t n = feed.take_buckets(out);
  EXPECT_EQ(n, 99u);  // the 100th bucket is still open
  int spikes = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(out[i].samples, 80u);
    EXPECT_EQ(out[i].t, static_cast<rac::rt::Nanos>(i) * 10'000'000);
    EXPECT_FLOAT_EQ(out[i].lo[2], -1.0f);
    if (out[i].hi[2] > 14.0f) {
      ++spikes;
      EXPECT_EQ(i, 4321u / 80u);
      EXPECT_FLOAT_EQ(out[i].hi[6], 14.5f);  // F, the magnitude, has it too
    }
  }
  EXPECT_EQ(spikes, 1);
}

TEST(DeskFeed, TheDrainThreadsCallAllocatesNothingAndAFullRingDropsAndCounts) {
  DeskFeed feed;
  feed.on_sample(sample(0, 0));
  constexpr std::uint64_t kBuckets = 3 * DeskFeed::kRingBuckets;  // far more than the ring holds
  {
    rac::test::AllocationScope scope;
    for (std::uint64_t i = 1; i <= kBuckets * 80; ++i) feed.on_sample(sample(i, 1.0));
    EXPECT_EQ(scope.count(), 0u);
  }
  std::vector<WrenchBucket> out(kBuckets);
  const std::size_t taken = feed.take_buckets(out);
  EXPECT_GE(taken, DeskFeed::kRingBuckets);
  EXPECT_GT(feed.dropped_buckets(), 0u);
  EXPECT_EQ(taken + feed.dropped_buckets(), kBuckets);  // every bucket kept or counted
}

TEST(DeskFeed, EventsStepsAndRowsBecomeMessagesAndALateBrowserGetsTheRows) {
  DeskFeed feed;
  feed.on_event(
      "t=1.500 safety operator_stop value=0.000: safe state (zero increments, NNC paused)");
  rac::cell::InsertionReport r;
  r.index = 3;
  r.result = "ok";
  feed.on_insertion(r);
  const auto messages = feed.take_messages();
  ASSERT_EQ(messages.size(), 2u);
  const auto event = nlohmann::json::parse(messages[0]);
  EXPECT_EQ(event["kind"], "safety");
  const auto row = nlohmann::json::parse(messages[1]);
  EXPECT_EQ(row["type"], "row");
  EXPECT_EQ(row["index"], 3);
  EXPECT_TRUE(feed.take_messages().empty());
  EXPECT_EQ(feed.history().size(), 2u);  // the event and the row, for the next browser
}

TEST(DeskEndpoint, APortAloneMeansLoopback) {
  const auto e = parse_desk_endpoint("8080");
  EXPECT_EQ(e.address, "127.0.0.1");
  EXPECT_EQ(e.port, 8080);
  const auto f = parse_desk_endpoint("127.0.0.1:0");
  EXPECT_EQ(f.port, 0);
  EXPECT_EQ(parse_desk_endpoint("0.0.0.0:9000").address, "0.0.0.0");
}

TEST(DeskEndpoint, BadAddressesAndPortsAreRefusedNamingThem) {
  for (const char* bad : {"", "abc", "70000", "127.0.0.1:", "localhost:80", "1.2.3:80", "80x"}) {
    try {
      (void)parse_desk_endpoint(bad);
      ADD_FAILURE() << bad;
    } catch (const DeskError& e) {
      EXPECT_NE(std::string(e.what()).find("--desk"), std::string::npos) << e.what();
    }
  }
}

TEST(DeskEndpoint, ANonLoopbackBindNeedsAToken) {
  EXPECT_NO_THROW(check_bind_allowed(parse_desk_endpoint("127.0.0.1:80"), ""));
  EXPECT_NO_THROW(check_bind_allowed(parse_desk_endpoint("127.1.2.3:80"), ""));
  try {
    check_bind_allowed(parse_desk_endpoint("0.0.0.0:8080"), "");
    ADD_FAILURE();
  } catch (const DeskError& e) {
    EXPECT_NE(std::string(e.what()).find("refusing to serve beyond this machine without a token"),
              std::string::npos);
  }
  EXPECT_THROW(check_bind_allowed(parse_desk_endpoint("192.168.1.5:80"), "short"), DeskError);
  EXPECT_NO_THROW(check_bind_allowed(parse_desk_endpoint("192.168.1.5:80"), "a-token-of-16-chars"));
}

TEST(DeskCommands, StopAndEstopNeedNoTokenInsertCampaignResetNeedTheRightOne) {
  const std::string token = "the-desk-token-0123";
  EXPECT_FALSE(refuse_desk_command(parse_desk_command(R"({"cmd":"stop"})"), ""));
  EXPECT_FALSE(refuse_desk_command(parse_desk_command(R"({"cmd":"estop"})"), token));
  for (const char* cmd : {"insert", "campaign", "reset"}) {
    const std::string frame = std::string(R"({"cmd":")") + cmd + R"(","args":[],"token":")";
    EXPECT_TRUE(refuse_desk_command(parse_desk_command(frame + token + "\"}"), "")) << cmd;
    EXPECT_TRUE(refuse_desk_command(parse_desk_command(frame + "nope\"}"), token)) << cmd;
    EXPECT_FALSE(refuse_desk_command(parse_desk_command(frame + token + "\"}"), token)) << cmd;
  }
  const auto other = refuse_desk_command(
      parse_desk_command(R"({"cmd":"kb","args":["save","x"],"token":"the-desk-token-0123"})"),
      token);
  ASSERT_TRUE(other);
  EXPECT_NE(other->find("not available from the desk"), std::string::npos);
}

TEST(DeskConfig, TheDeskSectionIsReadAndAShortTokenIsRefusedNamingTheKey) {
  rac::test::TempDir dir;
  const auto file = dir / "rac.toml";
  std::ofstream(file) << "[desk]\nlisten = \"127.0.0.1:8080\"\ntoken = \"0123456789abcdef\"\n";
  const auto c = rac::cell::load_rac_config(file);
  EXPECT_EQ(c.desk.listen, "127.0.0.1:8080");
  EXPECT_EQ(c.desk.token, "0123456789abcdef");
  std::ofstream(file) << "[desk]\ntoken = \"short\"\n";
  try {
    (void)rac::cell::load_rac_config(file);
    ADD_FAILURE();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("desk.token: a desk token needs at least 16"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(file) << "[desk]\nport = 80\n";
  EXPECT_THROW((void)rac::cell::load_rac_config(file), std::exception);
}

TEST(DeskCommands, MalformedFramesAreRefusedSayingWhy) {
  EXPECT_THROW((void)parse_desk_command("stop"), DeskError);
  EXPECT_THROW((void)parse_desk_command(R"({"args":[]})"), DeskError);
  EXPECT_THROW((void)parse_desk_command(R"({"cmd":"campaign","args":[1,2]})"), DeskError);
  EXPECT_THROW((void)parse_desk_command(R"({"cmd":"stop","token":5})"), DeskError);
  const auto c = parse_desk_command(R"({"cmd":"campaign","args":["smoke","2"]})");
  EXPECT_EQ(c.words, (std::vector<std::string>{"campaign", "smoke", "2"}));
}

}  // namespace
