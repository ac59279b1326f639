#include "tests/val/alter_link_fixture.hpp"

#include <cstdio>

namespace rac::test {

AlterLinkTest::AlterLinkTest() = default;

AlterLinkTest::~AlterLinkTest() {
  if (sched_) sched_->stop();
}

void AlterLinkTest::launch(const std::vector<std::string>& valsim_args) {
  std::vector<std::string> args = valsim_args;
  args.insert(args.end(), {"--priority", "70"});
  valsim_ = std::make_unique<val::ValsimProcess>(bin_dir() / "valsim", args,
                                                 (dir_ / "history.csv").string());
  alter_.emplace(val::SerialLine::open({valsim_->alter_line(), val::kDefaultAlterBaud}));
  terminal_.emplace(
      val::SerialLine::open({valsim_->supervisor_line(), val::kDefaultSupervisorBaud}));
  sched_ = std::make_unique<cell::AlterScheduler>(config_, *alter_, rt::real_clock(), commands_,
                                                  completions_, status_, &events_);
  (void)sched_->start({"rac-alter", -1, 80, 64 * 1024});
  supervise("CALIBRATE");
  std::printf("%s\n", config_.timing.describe().c_str());
}

val::Increment AlterLinkTest::increment(std::uint64_t k) {
  return {0.01 * static_cast<double>(1 + k % 37), 0.01 * static_cast<double>(1 + k % 11),
          -0.01 * static_cast<double>(1 + k % 5), 0.0,
          0.01 * static_cast<double>(k % 3),      0.0};
}

void AlterLinkTest::push_commands(std::uint64_t first, std::uint64_t last) {
  for (std::uint64_t k = first; k <= last; ++k) ASSERT_TRUE(commands_.try_push({k, increment(k)}));
}

void AlterLinkTest::supervise(const std::string& command) {
  const val::SupervisorReply r = terminal_->execute(command);
  ASSERT_TRUE(r.ok) << command << ": " << r.text();
}

std::string AlterLinkTest::machine_delay_beyond(long staged_late) {
  const long late = valsim_->status_value("late");
  // A cycle VAL itself started late (its CPU was taken for more than a tenth of a period) can
  // make the host see silence where VAL was only held up: that outcome is the machine's too.
  const long late_starts = valsim_->status_value("late_starts");
  if (late <= staged_late && late_starts == 0) return "";
  char buf[360];
  std::snprintf(buf, sizeof buf,
                "the machine delayed the link: VAL saw %ld late (%ld staged) and started %ld "
                "cycles late; host turnaround max "
                "%.0f us over %llu replies (%llu past its budget); beyond the wire at VAL up to "
                "%lld us; VAL's own lag (not charged) up to %lld us",
                late, staged_late, late_starts, sched_->monitor().used().summary().max_us,
                static_cast<unsigned long long>(sched_->monitor().used().summary().count),
                static_cast<unsigned long long>(sched_->monitor().missed()),
                valsim_->status_value("late_delay_max_us"),
                valsim_->status_value("sim_lag_max_us"));
  return buf;
}

std::string AlterLinkTest::delivery_held(const cell::LinkEvent& seen, rt::Nanos last_request_at,
                                         const char* written_key, const char* what) {
  if (seen.time - last_request_at <= period()) return "";
  const rt::Nanos written = valsim_->status_value(written_key);
  const rt::Nanos val_took = written - last_request_at;  // VAL's window, plus its own lag
  const rt::Nanos held = seen.time - written;            // the transport and the host's read
  const long long stalled = witness_.worst_ns();
  const bool val_late = val_took > period();
  const bool machine_held = held > kPromptRead && stalled + kPromptRead >= held;
  if (!val_late && !machine_held) return "";  // the host's own delay: judged
  char buf[360];
  std::snprintf(buf, sizeof buf,
                "the machine held the %s: VAL sent it %.1f ms after the host's last request "
                "(its window is under one period, %.1f ms) and the host saw it %.1f ms after "
                "that, while a SCHED_OTHER witness thread was kept from a CPU for up to "
                "%.1f ms (the pty's kernel worker is SCHED_OTHER too)",
                what, static_cast<double>(val_took) / 1e6, static_cast<double>(period()) / 1e6,
                static_cast<double>(held) / 1e6, static_cast<double>(stalled) / 1e6);
  return buf;
}

std::string AlterLinkTest::expect_seen_within_period(const cell::LinkEvent& seen,
                                                     rt::Nanos last_request_at,
                                                     const char* written_key, const char* what) {
  std::string held = delivery_held(seen, last_request_at, written_key, what);
  if (held.empty()) {
    EXPECT_LE(seen.time - last_request_at, period())
        << "the " << what << " was seen within one period";
  }
  return held;
}

void AlterLinkTest::drain() {
  while (auto e = events_.try_pop()) seen_events_.push_back(*e);
  while (auto c = completions_.try_pop()) seen_completions_.push_back(*c);
}

std::optional<cell::LinkEvent> AlterLinkTest::event(cell::LinkEventKind kind) const {
  for (const auto& e : seen_events_) {
    if (e.kind == kind) return e;
  }
  return std::nullopt;
}

void AlterLinkTest::expect_consistent_motion_history() {
  ASSERT_EQ(valsim_->quit(), 0);
  std::vector<val::Increment> applied;
  for (const auto& h : valsim_->history()) {
    if ((h.flags & val::kFlagCommand) != 0) applied.push_back(h.values);
  }
  ASSERT_EQ(applied.size(), seen_completions_.size());
  for (std::size_t i = 0; i < seen_completions_.size(); ++i) {
    const cell::MotionCompletion& c = seen_completions_[i];
    EXPECT_EQ(c.command_seq, i + 1) << "a duplicate or a gap at completion " << i;
    EXPECT_EQ(c.outcome, cell::CompletionOutcome::kApplied);
    const auto want = increment(c.command_seq).values(), got = applied[i].values();
    for (std::size_t a = 0; a < 6; ++a)
      EXPECT_NEAR(got[a], want[a], 1e-9) << "command " << c.command_seq;
  }
}

}  // namespace rac::test
