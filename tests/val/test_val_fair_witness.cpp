// The simulated VAL as a fair witness on the real clock (io/val/sim/val_simulator.hpp): who
// was late — the host, the transport or the simulator itself — is told apart, and only the
// host's lateness is an ALTER fault against the host.
//
// Each test runs VAL in real time (its own thread) against a scripted host on a second
// thread, over pty pairs, at the real 28 ms period:
//  - the simulator late: a SCHED_FIFO hog takes VAL's CPU just before the host replies, so
//    the reply waits ~40 ms for VAL (not for the host): simulator lag, the reply applied;
//  - the transport late: a relay between VAL and the host holds the reply 35 ms: a late
//    reply, reported with its delay beyond the wire time, VAL's own lag ~0;
//  - the host late (an injected stall): a late reply, repeated, exactly as before.
// Timing tests on a shared machine: when the machine's stall, not the staged one, decides a
// cycle (the host itself replied late, the hog did not get the CPU) the test skips and says so.
#include <gtest/gtest.h>
#include <semaphore.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "io/val/alter_messages.hpp"
#include "io/val/frame_codec.hpp"
#include "io/val/serial_line.hpp"
#include "io/val/sim/val_simulator.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/shared_memory.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::val {
namespace {

constexpr rt::Nanos kHog = 40 * rt::kNanosPerMilli;  // longer than a period
constexpr rt::Nanos kRelayHold = 35 * rt::kNanosPerMilli;

bool fifo_available() {
  std::atomic<bool> ok{false};
  std::thread t([&] { ok = rt::configure_current_thread({"rac-probe", -1, 1, 0}).realtime(); });
  t.join();
  return ok.load();
}

void write_message(SerialLine& line, const Message& m) {
  std::array<std::uint8_t, kMaxFramedMessage> frame{};
  const EncodeResult e = encode_framed(m, frame);
  ASSERT_TRUE(e.ok());
  (void)line.write_all({frame.data(), e.size}, rt::kNanosPerSecond);
}

// The host side: acknowledges ALTER, answers each request. `before_reply` runs between the
// request's last byte and the reply (the test's staging); turnaround_ns keeps the host's own
// request-to-reply time of the last reply.
class ScriptedHost {
 public:
  ScriptedHost(SerialLine line, std::function<void()> before_reply,
               std::function<void()> before_ack = {})
      : line_(std::move(line)),
        before_reply_(std::move(before_reply)),
        before_ack_(std::move(before_ack)) {
    thread_ = std::thread([this] { run(); });
  }
  ~ScriptedHost() {
    stop_ = true;
    thread_.join();
  }
  std::atomic<rt::Nanos> turnaround_ns{0};
  std::atomic<int> replies{0};

 private:
  void run() {
    (void)rt::configure_current_thread({"host", 1, 30, 0});
    FrameDecoder decoder;
    std::array<std::uint8_t, 256> buf{};
    while (!stop_) {
      const IoResult got = line_.read_some(buf, 20 * rt::kNanosPerMilli);
      if (got.status != IoStatus::kOk) continue;
      const rt::Nanos t_read = rt::real_clock().now();
      for (std::size_t i = 0; i < got.bytes; ++i) {
        if (decoder.feed(buf[i]) != FrameDecoder::Event::kFrame) continue;
        const ParseResult p = parse_message(decoder.frame());
        if (!p.ok()) continue;
        if (const auto* start = std::get_if<AlterStart>(&p.message)) {
          if (before_ack_) before_ack_();
          write_message(line_, Ack{start->mode});
        } else if (const auto* request = std::get_if<PathRequest>(&p.message)) {
          if (before_reply_) before_reply_();
          PathReply reply;
          reply.seq = request->seq;
          reply.values.dx = 0.1;
          turnaround_ns = rt::real_clock().now() - t_read;
          write_message(line_, reply);
          ++replies;
        }
      }
    }
  }
  SerialLine line_;
  std::function<void()> before_reply_;
  std::function<void()> before_ack_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// A thread that, on release, spins on `cpu` at SCHED_FIFO 20 for kHog: whoever shares the CPU
// at a lower priority waits that long for it.
class CpuHog {
 public:
  explicit CpuHog(int cpu) {
    ::sem_init(&go_, 0, 0);
    thread_ = std::thread([this, cpu] {
      ok_ = rt::configure_current_thread({"hog", cpu, 20, 0}).realtime();
      while (::sem_wait(&go_) == 0 && !stop_) {
        running_ = true;
        const rt::Nanos end = rt::real_clock().now() + kHog;
        while (rt::real_clock().now() < end) {
        }
        running_ = false;
      }
    });
  }
  ~CpuHog() {
    stop_ = true;
    ::sem_post(&go_);
    thread_.join();
    ::sem_destroy(&go_);
  }
  /// Starts a spin and returns once it runs (the CPU is taken).
  void take_cpu() {
    ::sem_post(&go_);
    while (!running_) std::this_thread::yield();
  }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  sem_t go_{};
  std::atomic<bool> ok_{false}, stop_{false}, running_{false};
  std::thread thread_;
};

// Runs VAL for `cycles` ALTER cycles on its own thread (CPU `cpu`, SCHED_FIFO 10) and returns
// each cycle's result and timing.
struct CycleRecord {
  CycleResult result;
  CycleTiming timing;
};
std::vector<CycleRecord> run_val(ValSimulator& val, int cycles, int cpu) {
  std::vector<CycleRecord> out;
  std::thread t([&] {
    (void)rt::configure_current_thread({"val", cpu, 10, 0});
    (void)val.execute("CALIBRATE");
    if (val.execute("EXECUTE ALTER").at(0).rfind("ALTER started", 0) != 0) return;
    for (int i = 0; i < cycles && val.alter_active(); ++i) {
      const CycleResult r = val.run_cycle();
      out.push_back({r, val.last_cycle_timing()});
    }
    (void)val.execute("ABORT");
  });
  t.join();
  return out;
}

TEST(FairWitness, AReplyThatWaitedForVALsOwnCpuIsSimulatorLagNotALateReply) {
  if (!fifo_available()) GTEST_SKIP() << "needs SCHED_FIFO (root or CAP_SYS_NICE)";
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "needs two CPUs";
  CpuHog hog(0);
  PtyPair alter, supervisor;
  bool hog_now = false;
  ScriptedHost host(SerialLine::open({alter.slave_path(), kDefaultAlterBaud}), [&] {
    if (hog_now) hog.take_cpu();  // VAL's CPU is taken before the reply goes out
  });
  ValSimulator val({}, alter.take_master(), supervisor.take_master(), rt::real_clock(),
                   TimingMode::kRealTime);
  hog_now = true;
  const auto cycles = run_val(val, 3, 0);
  ASSERT_EQ(cycles.size(), 3U);
  if (host.turnaround_ns.load() > 5 * rt::kNanosPerMilli) {
    GTEST_SKIP() << "the machine stalled the host itself (" << host.turnaround_ns.load() / 1000
                 << " us turnaround): not the case staged here";
  }
  int lagged = 0;
  for (const auto& c : cycles) {
    if (c.timing.own_lag < 30 * rt::kNanosPerMilli) continue;  // the hog did not hold VAL
    ++lagged;
    // VAL read the reply after its deadline, yet it was applied: VAL's own lag is not charged.
    EXPECT_GT(c.timing.reply_read, c.timing.deadline);
    EXPECT_EQ(c.result, CycleResult::kApplied);
  }
  if (lagged == 0) {
    GTEST_SKIP() << "the kernel delivered the pty's bytes on the hogged CPU (its worker, not "
                    "VAL, waited): VAL's own lag could not be staged on this run";
  }
  EXPECT_EQ(val.stats().late, 0U);
  EXPECT_NE(val.stats().last_abort, AbortCode::kReplyTimeout);  // (the test's own ABORT ends it)
  EXPECT_GE(val.stats().sim_lag, static_cast<std::uint64_t>(lagged));
  EXPECT_GE(val.stats().sim_lag_max, 30 * rt::kNanosPerMilli);
  EXPECT_NE(val.status_line().find(" sim_lag="), std::string::npos);
}

// Copies bytes between two lines; the host-to-VAL direction is held `hold` first (a slow
// transport: the host's reply left in time, it reaches VAL late).
class SlowRelay {
 public:
  SlowRelay(SerialLine val_side, SerialLine host_side, rt::Nanos hold)
      : val_(std::move(val_side)), host_(std::move(host_side)), hold_(hold) {
    thread_ = std::thread([this] { run(); });
  }
  ~SlowRelay() {
    stop_ = true;
    thread_.join();
  }

 private:
  void run() {
    (void)rt::configure_current_thread({"relay", 1, 25, 0});
    std::array<std::uint8_t, 256> buf{};
    while (!stop_) {
      IoResult got = val_.read_some(buf, rt::kNanosPerMilli);
      if (got.status == IoStatus::kOk)
        (void)host_.write_all({buf.data(), got.bytes}, rt::kNanosPerSecond);
      got = host_.read_some(buf, rt::kNanosPerMilli);
      if (got.status == IoStatus::kOk) {
        std::this_thread::sleep_for(std::chrono::nanoseconds(hold_));
        (void)val_.write_all({buf.data(), got.bytes}, rt::kNanosPerSecond);
      }
    }
  }
  SerialLine val_, host_;
  rt::Nanos hold_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(FairWitness, AReplyHeldInTheTransportIsLateWithItsDelayAndNoSimulatorLag) {
  PtyPair val_link, host_link, supervisor;
  SlowRelay relay(SerialLine::open({val_link.slave_path(), kDefaultAlterBaud}),
                  host_link.take_master(), kRelayHold);
  ScriptedHost host(SerialLine::open({host_link.slave_path(), kDefaultAlterBaud}), {});
  ValSimulator val({}, val_link.take_master(), supervisor.take_master(), rt::real_clock(),
                   TimingMode::kRealTime);
  // The handshake's acknowledgement goes through the relay too (35 ms, inside VAL's 500 ms).
  const auto cycles = run_val(val, 2, -1);
  ASSERT_EQ(cycles.size(), 2U);
  const CycleRecord& c = cycles[0];
  if (host.turnaround_ns.load() > 5 * rt::kNanosPerMilli ||
      c.timing.own_lag > 5 * rt::kNanosPerMilli) {
    GTEST_SKIP() << "the machine stalled the host (" << host.turnaround_ns.load() / 1000
                 << " us) or VAL (" << c.timing.own_lag / 1000 << " us): not the case staged here";
  }
  // The first request's reply is held past VAL's deadline: late, and VAL repeats...
  EXPECT_EQ(c.result, CycleResult::kLate);
  EXPECT_EQ(val.stats().sim_lag, 0U);
  // ...then it arrives during the repeat's cycle, and VAL reports how long it took beyond the
  // wire time: the relay's hold, while the host's own turnaround stayed tiny (the transport).
  EXPECT_EQ(cycles[1].result, CycleResult::kApplied);
  EXPECT_GE(cycles[1].timing.missed_reply_delay, kRelayHold - 2 * rt::kNanosPerMilli);
  EXPECT_GE(val.stats().late_delay_max, kRelayHold - 2 * rt::kNanosPerMilli);
  EXPECT_NE(val.status_line().find(" late_delay_max_us="), std::string::npos);
  EXPECT_LT(host.turnaround_ns.load(), 5 * rt::kNanosPerMilli);
}

TEST(FairWitness, AHostThatRepliesLateIsStillLateAndRepeated) {
  PtyPair alter, supervisor;
  ScriptedHost host(SerialLine::open({alter.slave_path(), kDefaultAlterBaud}),
                    [] { std::this_thread::sleep_for(std::chrono::milliseconds(35)); });
  ValSimulator val({}, alter.take_master(), supervisor.take_master(), rt::real_clock(),
                   TimingMode::kRealTime);
  const auto cycles = run_val(val, 1, -1);
  ASSERT_EQ(cycles.size(), 1U);
  if (cycles[0].timing.own_lag > 5 * rt::kNanosPerMilli) {
    GTEST_SKIP() << "the machine stalled VAL itself (" << cycles[0].timing.own_lag / 1000
                 << " us): not the case staged here";
  }
  EXPECT_EQ(cycles[0].result, CycleResult::kLate);
  EXPECT_EQ(val.stats().late, 1U);
  EXPECT_EQ(val.stats().sim_lag, 0U);
}

// ---- the simulated clock: no real-time wait decides an outcome (issue 14, item 8) ----

TEST(LockStepPatience, AHostSlowInRealTimeIsWaitedForAtTheHandshakeAndTheReply) {
  rt::SimClock clock = rt::SimClock::create(rt::unique_shm_name("valsim-patience"));
  PtyPair alter, supervisor;
  // Longer than real-time VAL's 500 ms acknowledgement rule and than the 1 s the lock-step
  // reply wait used to allow: a host descheduled that long on a loaded machine.
  ScriptedHost host(
      SerialLine::open({alter.slave_path(), kDefaultAlterBaud}),
      [] { std::this_thread::sleep_for(std::chrono::milliseconds(1200)); },
      [] { std::this_thread::sleep_for(std::chrono::milliseconds(700)); });
  ValSimulator val({}, alter.take_master(), supervisor.take_master(), clock, TimingMode::kLockStep);
  int asked = 0;
  val.set_peer_alive([&] { return ++asked > 0; });
  (void)val.execute("CALIBRATE");
  ASSERT_EQ(val.execute("EXECUTE ALTER").at(0).rfind("ALTER started", 0), 0U);
  EXPECT_EQ(val.run_cycle(), CycleResult::kApplied);
  EXPECT_EQ(val.stats().late, 0U);
  EXPECT_EQ(clock.now(), 0);  // simulated time stood still while VAL waited
  EXPECT_GT(asked, 0);        // the wait asked whether the host lives, not the time
}

TEST(LockStepPatience, AHostThatIsGoneEndsTheWait) {
  rt::SimClock clock = rt::SimClock::create(rt::unique_shm_name("valsim-gone"));
  PtyPair alter, supervisor;
  ScriptedHost host(SerialLine::open({alter.slave_path(), kDefaultAlterBaud}),
                    [] { std::this_thread::sleep_for(std::chrono::seconds(3)); });
  ValSimulator val({}, alter.take_master(), supervisor.take_master(), clock, TimingMode::kLockStep);
  std::atomic<bool> alive{true};
  val.set_peer_alive([&] { return alive.load(); });
  (void)val.execute("CALIBRATE");
  ASSERT_EQ(val.execute("EXECUTE ALTER").at(0).rfind("ALTER started", 0), 0U);
  std::thread gone([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    alive = false;  // the host's process ended
  });
  EXPECT_EQ(val.run_cycle(), CycleResult::kLate);
  gone.join();
}

}  // namespace
}  // namespace rac::val
