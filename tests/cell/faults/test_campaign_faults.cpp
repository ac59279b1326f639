// Fault injection end to end: `rac campaign --inject SPEC` against cellsim, one test per fault
// kind. Each runs a short campaign and checks the four things issue 7 asks of every fault:
//  - the safe state was entered when the fault warrants it (or the link absorbed the fault
//    and counted it);
//  - the cause, as the report's structured fault records (docs/report.schema.json "faults":
//    kind, cause, insertion, time, value, flags, injected) and its counters give it; the log's
//    wording is for people and is not asserted here;
//  - the knowledge base intact: the PKB file untouched, the saved EKB loads and holds the PKB
//    plus exactly the patterns the report says were accepted;
//  - a clean resume: the next insertion runs to a proper result, and every step VAL confirmed
//    moved the arm by exactly one increment (no duplicate, no lost increment across the
//    fault, whatever the link went through).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "nnc/kb_file.hpp"
#include "tests/cell/faults/fault_campaign_run.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using nlohmann::json;
using rac::test::faults::CampaignRun;
using rac::test::faults::config_with;
using rac::test::faults::kSourceConfig;
using rac::test::faults::read_file;

constexpr double kLinearMm = 0.4;  // the rac profile's increments
constexpr double kAngularDeg = 0.2;
constexpr double kStartHeightMm = 8.0;  // VAL's belief after PLACE (config/cell/cell.toml)

// `rac campaign <args> --profile rac` on circular-chamfered (insertions at (-0.8, -0.4, 0),
// learning ON). `config_dir` defaults to the source tree's.
void run_campaign(CampaignRun& run, const std::string& args,
                  const std::filesystem::path& config_dir = kSourceConfig) {
  run.pkb_before = read_file(config_dir / "kb" / "pkb_taught_chamfered.csv");
  rac::test::faults::run_campaign(run, "circular-chamfered", args, config_dir);
}

// What the host's link absorbed (report.json "alter.link": its decoder of VAL's bytes).
const json& link_counters(const CampaignRun& run) { return run.report.at("alter").at("link"); }

// The one fault_injected record of `kind` (as --inject spells it): sent in insertion
// `insertion` and marked injected. Returns it (null when missing or not one).
json expect_injected(const CampaignRun& run, const std::string& kind, int insertion) {
  const auto sent = run.faults("fault_injected", kind);
  EXPECT_EQ(sent.size(), 1u) << run.all_events();
  if (sent.size() != 1) return nullptr;
  EXPECT_EQ(sent[0].at("insertion"), insertion) << sent[0];
  EXPECT_EQ(sent[0].at("injected"), true) << sent[0];
  EXPECT_EQ(run.count_faults("injection_refused"), 0) << run.all_events();
  return sent[0];
}

// VAL repeated exactly one request, the one the fault cost, in insertion 1: its link record
// (attributed to the injected fault), the host's counter and VAL's own.
void expect_one_repeat(const CampaignRun& run) {
  const auto repeats = run.faults("link_event", "repeated_request");
  ASSERT_EQ(repeats.size(), 1u) << run.all_events();
  EXPECT_EQ(repeats[0].at("insertion"), 1) << repeats[0];
  EXPECT_EQ(repeats[0].at("injected"), true) << repeats[0];
  EXPECT_EQ(run.report.at("alter").at("repeated").get<int>(), 1);
  EXPECT_EQ(simulator_status(run).at("repeats"), 1);
}

// A result the procedure reaches on its own (not a safe state).
bool proper(const json& insertion) {
  static const std::set<std::string> kProper{"ok", "timeout", "oscillation"};
  return kProper.count(insertion.at("result").get<std::string>()) != 0;
}

// Safety trips among the report's fault records.
int safety_trips(const CampaignRun& run) { return run.count_faults("safety_trip"); }

// The PKB file is untouched; the EKB the controller saved (if it learnt anything) loads, and
// holds the PKB's pairs first, then exactly the patterns the report says were accepted.
void expect_knowledge_base_intact(const CampaignRun& run) {
  const auto pkb_file = kSourceConfig / "kb" / "pkb_taught_chamfered.csv";
  EXPECT_EQ(read_file(pkb_file), run.pkb_before) << "the PKB file changed";
  const auto pkb = rac::nnc::load_knowledge_base(pkb_file);
  int accepted = 0;
  for (const auto& i : run.report.at("insertions")) accepted += i.at("new_patterns").get<int>();
  const auto ekb_file = run.dir / "ekb.kb";
  if (accepted == 0) {
    EXPECT_FALSE(std::filesystem::exists(ekb_file)) << "an EKB was saved without a new pattern";
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(ekb_file));
  const auto ekb = rac::nnc::load_knowledge_base(ekb_file);  // throws if it is damaged
  ASSERT_EQ(ekb.pkb_size(), pkb.size());
  for (std::size_t i = 0; i < pkb.size(); ++i) {
    EXPECT_EQ(ekb.pairs()[i].motion, pkb.pairs()[i].motion) << "pair " << i;
    EXPECT_LT((ekb.pairs()[i].pattern - pkb.pairs()[i].pattern).cwiseAbs().maxCoeff(), 1e-6)
        << "pair " << i;
  }
  EXPECT_EQ(ekb.learnt_size(), static_cast<std::size_t>(accepted));
}

// The axis (0..5) and sign of a motion name ("X+", "Rz-").
std::pair<int, int> axis_of(const std::string& motion) {
  const bool rotation = motion.size() == 3;
  const char a = motion[rotation ? 1 : 0];
  const int axis = (a == 'x' || a == 'X' ? 0 : a == 'y' || a == 'Y' ? 1 : 2) + (rotation ? 3 : 0);
  return {axis, motion.back() == '+' ? +1 : -1};
}

// Every confirmed step of insertion `index` (1-based) moved VAL's pose by exactly one
// increment of its motion, from the start pose on: a duplicated reply would show a double
// step, a lost one no step.
void expect_exact_increments(const CampaignRun& run, int index) {
  char name[64];
  std::snprintf(name, sizeof name, "insertion-%03d.csv", index);
  std::istringstream csv(read_file(run.dir / "traces" / name));
  std::string line;
  std::getline(csv, line);  // header
  std::array<double, 6> last{0, 0, kStartHeightMm, 0, 0, 0};
  int steps = 0;
  while (std::getline(csv, line)) {
    // Split keeping empty fields (the contact column may be empty); the reason column may
    // hold commas, so the pose is read from the end: x y z rx ry rz, then contact.
    std::vector<std::string> f{""};
    for (const char c : line) {
      if (c == ',')
        f.emplace_back();
      else
        f.back() += c;
    }
    ASSERT_GE(f.size(), 26u) << line;
    const std::string motion = f[2];
    const auto [axis, sign] = axis_of(motion);
    std::array<double, 6> pose{};
    for (int k = 0; k < 6; ++k)
      pose[static_cast<std::size_t>(k)] = std::stod(f[f.size() - 7 + static_cast<std::size_t>(k)]);
    for (int k = 0; k < 6; ++k) {
      const double moved = pose[static_cast<std::size_t>(k)] - last[static_cast<std::size_t>(k)];
      const double want = k == axis ? sign * (k < 3 ? kLinearMm : kAngularDeg) : 0.0;
      EXPECT_NEAR(moved, want, 2e-4)
          << "insertion " << index << " step " << f[0] << " (" << motion << ") axis " << k;
    }
    last = pose;
    ++steps;
  }
  EXPECT_GT(steps, 0) << "insertion " << index << " has no confirmed step";
}

// The link absorbed a VAL-side fault of one cycle: no safe state, no abort, the insertion it
// hit went on to a proper result with exact increments across the fault, the knowledge base
// intact.
void expect_absorbed(const CampaignRun& run) {
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(safety_trips(run), 0) << run.all_events();
  EXPECT_EQ(run.report.at("alter").at("aborts").get<int>(), 0);
  for (std::size_t i = 0; i < run.report.at("insertions").size(); ++i) {
    EXPECT_TRUE(proper(run.insertion(i))) << run.insertion(i).dump();
    expect_exact_increments(run, static_cast<int>(i + 1));
  }
  expect_knowledge_base_intact(run);
}

// A fault that warrants the safe state (injected as `injection`) hit insertion 1: it stopped
// with `result`; the report's one safety trip is in insertion 1 with one of `causes`,
// attributed to the injection and not before it was sent; and after the campaign's
// reposition and reset insertion 2 ran cleanly.
void expect_safe_stop_then_resume(const CampaignRun& run, const std::string& injection,
                                  const std::string& result,
                                  const std::vector<std::string>& causes) {
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_EQ(run.report.at("insertions").size(), 2u);
  EXPECT_EQ(run.insertion(0).at("result"), result) << run.insertion(0).dump();
  const json sent = expect_injected(run, injection, 1);
  const auto trips = run.faults("safety_trip");
  ASSERT_EQ(trips.size(), 1u) << run.all_events();
  const json& trip = trips[0];
  EXPECT_NE(std::find(causes.begin(), causes.end(), trip.at("cause").get<std::string>()),
            causes.end())
      << trip;
  EXPECT_EQ(trip.at("insertion"), 1) << trip;
  EXPECT_EQ(trip.at("injected"), true) << trip;
  if (sent.is_object()) {
    EXPECT_GE(trip.at("time_s").get<double>(), sent.at("time_s").get<double>()) << trip;
  }
  expect_exact_increments(run, 1);
  EXPECT_TRUE(proper(run.insertion(1))) << run.insertion(1).dump() << "\n" << run.all_events();
  EXPECT_GT(run.insertion(1).at("total_motions").get<int>(), 10);
  expect_exact_increments(run, 2);
  expect_knowledge_base_intact(run);
}

}  // namespace

// ---- ALTER line faults the link must absorb ----

TEST(CampaignFaults, AlterStallIsOneLateReplyThatVALRepeatsAndTheLinkSurvives) {
  // Real time: lock-step does not charge the host's turnaround. Six steps keep it short. The
  // simulated JR3 may pause on a loaded machine for more than the 5 ms the sampler allows:
  // give it 100 ms (this test is about the ALTER line).
  rac::test::TempDir cfg;
  const auto config = config_with(
      cfg, {{"max_steps = 400", "max_steps = 6"}, {"stale_cycles = 40 ", "stale_cycles = 800 "}});
  CampaignRun run;
  run_campaign(run, "--clock real --insertions 1 --inject alter-stall@cycle=40:35ms", config);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_TRUE(run.report.contains("alter")) << run.output;
  // Deadlines mean something only when the machine kept them: this run, judged on its own.
  if (const std::string why = machine_stalled(run); !why.empty()) {
    GTEST_SKIP() << "the machine decided this run: " << why;
  }
  const auto& alter = run.report.at("alter");
  EXPECT_EQ(run.report.at("clock"), "real");
  // The host's monitor saw its own late reply, the staged one and no other: request 40's
  // turnaround is the 35 ms stall (and less than the two periods a streak would need).
  const auto late = run.faults("link_event", "late_reply");
  ASSERT_EQ(late.size(), 1u) << run.all_events();
  EXPECT_EQ(late[0].at("insertion"), 1) << late[0];
  EXPECT_EQ(late[0].at("injected"), true) << late[0];
  const double turnaround_ms = late[0].at("value").get<double>();
  EXPECT_GE(turnaround_ms, 35.0) << late[0];
  EXPECT_LT(turnaround_ms, 2 * 28.0) << late[0];
  EXPECT_EQ(alter.at("late").get<int>(), 1);
  // VAL saw it too and asked again, for that reply: the repeat carries the same turnaround.
  expect_one_repeat(run);
  const json repeat = run.faults("link_event", "repeated_request").at(0);
  EXPECT_DOUBLE_EQ(repeat.at("value").get<double>(), turnaround_ms) << repeat;
  EXPECT_GE(repeat.at("time_s").get<double>(), late[0].at("time_s").get<double>()) << repeat;
  // One late reply is not a streak: no abort, no safe state, and the insertion went on to its
  // step limit.
  EXPECT_EQ(alter.at("aborts").get<int>(), 0);
  EXPECT_EQ(run.count_faults("link_event", "alter_abort"), 0) << run.all_events();
  EXPECT_EQ(safety_trips(run), 0) << run.all_events();
  EXPECT_EQ(simulator_status(run).at("aborts"), 0);
  EXPECT_EQ(run.insertion(0).at("result"), "timeout") << run.insertion(0).dump();
  EXPECT_EQ(run.insertion(0).at("total_motions").get<int>(), 6);
  expect_exact_increments(run, 1);
  expect_knowledge_base_intact(run);
}

// Issue 12: on the real clock the simulated cell is a fair witness (its DSP beside the sampler,
// VAL beside the ALTER thread, VAL's own lateness not charged), so real-clock insertions
// succeed: the same results as on the simulated clock, no spurious sensor fault, no late reply.
TEST(CampaignRealClock, ThreeInsertionsOnTheRealClockAllSucceedWithNoSafetyTrip) {
  CampaignRun run;
  run_campaign(run, "--clock real --insertions 3");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_EQ(run.report.at("clock"), "real");
  const auto& alter = run.report.at("alter");
  const auto sim = simulator_status(run);
  bool all_ok = true;
  for (std::size_t i = 0; i < 3; ++i) all_ok = all_ok && run.insertion(i).at("result") == "ok";
  const bool clean = alter.at("late") == 0 && sim.at("late") == 0 &&
                     run.count_faults("safety_trip") == 0 && alter.at("aborts") == 0 &&
                     alter.at("repeated") == 0 && all_ok;
  // A clean run passes however loaded the machine was. A run that is not clean is judged:
  // VAL's own lateness is not charged; VAL held up, or replies the host sent in time held in
  // the pty's kernel worker (SCHED_OTHER) on a loaded machine, are the machine's: say so
  // rather than fail on its account. A late reply the host measured under SCHED_FIFO is not.
  if (!clean) {
    if (const std::string why = machine_stalled(run); !why.empty()) {
      GTEST_SKIP() << "the machine decided this run: " << why << "(host turnaround max "
                   << alter.at("turnaround_us").at("max") << " us)";
    }
  }
  EXPECT_EQ(alter.at("late").get<int>(), 0) << run.all_events();
  EXPECT_EQ(sim.at("late"), 0) << run.all_events();
  EXPECT_EQ(run.count_faults("safety_trip"), 0) << run.all_events();
  EXPECT_EQ(alter.at("aborts").get<int>(), 0) << run.all_events();
  EXPECT_EQ(alter.at("repeated").get<int>(), 0) << run.all_events();
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(run.insertion(i).at("result"), "ok") << run.insertion(i).dump();
  }
  std::printf(
      "simulator lag cycles (not charged): %lld, largest %lld us; VAL's late starts: %lld\n",
      sim.at("sim_lag"), sim.at("sim_lag_max_us"), sim.at("late_starts"));
}

TEST(CampaignFaults, AlterSqueezeMakesOneReplyLateAndVALRepeatsIt) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject alter-squeeze@cycle=60:20ms");
  expect_absorbed(run);
  expect_injected(run, "alter-squeeze", 1);
  // 8 ms left for ~13 ms of wire: that one reply arrives late; VAL repeats the request once.
  expect_one_repeat(run);
  EXPECT_EQ(simulator_status(run).at("late"), 1);
  // The wire's fault, not the host's: lock-step charges no turnaround, the host was not late.
  EXPECT_EQ(run.count_faults("link_event", "late_reply"), 0) << run.all_events();
  EXPECT_EQ(run.faults("link_event", "repeated_request").at(0).at("value"), 0.0);
}

TEST(CampaignFaults, ACorruptFrameIsDroppedCountedAndItsRequestRepeated) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject frame-corrupt@cycle=60");
  expect_absorbed(run);
  expect_injected(run, "frame-corrupt", 1);
  const json& link = link_counters(run);
  EXPECT_EQ(link.at("rx_bad_check"), 1) << link;  // the host's decoder refused exactly that frame
  EXPECT_EQ(link.at("rx_garbage"), 0) << link;
  EXPECT_EQ(link.at("bad_messages"), 0) << link;
  expect_one_repeat(run);  // no reply to it: VAL asked again
}

TEST(CampaignFaults, GarbageBeforeARequestIsSkippedWithoutCostingACycle) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject garbage@cycle=60");
  expect_absorbed(run);
  expect_injected(run, "garbage", 1);
  const json& link = link_counters(run);
  EXPECT_GE(link.at("rx_garbage"), 64) << link;  // the 64 bytes of line noise, skipped, counted
  EXPECT_EQ(link.at("rx_bad_check"), 0) << link;
  EXPECT_EQ(link.at("bad_messages"), 0) << link;
  // The request behind it was answered in time.
  EXPECT_EQ(run.report.at("alter").at("repeated").get<int>(), 0);
  EXPECT_EQ(run.count_faults("link_event"), 0) << run.all_events();
  EXPECT_EQ(simulator_status(run).at("repeats"), 0);
}

TEST(CampaignFaults, ADroppedRequestIsRepeatedByVALAndIsNotSilence) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject drop-request@cycle=60");
  expect_absorbed(run);
  expect_injected(run, "drop-request", 1);
  expect_one_repeat(run);  // the next request repeats the lost one
  // A 2-period gap is not silence: no lost link.
  EXPECT_EQ(run.count_faults("link_event", "link_lost"), 0) << run.all_events();
}

// ---- ALTER line faults that warrant the safe state ----

TEST(CampaignFaults, ALineBreakStopsTheInsertionSafelyAndTheCellStaysStopped) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject line-break@insertion=1,step=5");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(run.insertion(0).at("result"), "alter_abort") << run.insertion(0).dump();
  const json sent = expect_injected(run, "line-break", 1);
  const auto trips = run.faults("safety_trip", "alter_abort");
  ASSERT_EQ(trips.size(), 1u) << run.all_events();
  EXPECT_EQ(trips[0].at("insertion"), 1) << trips[0];
  EXPECT_EQ(trips[0].at("injected"), true) << trips[0];  // the break was injected this session
  const auto link = run.faults("link_event", "link_lost");
  ASSERT_EQ(link.size(), 1u) << run.all_events();
  EXPECT_EQ(link[0].at("insertion"), 1) << link[0];
  EXPECT_EQ(link[0].at("injected"), true) << link[0];
  if (sent.is_object()) {
    EXPECT_GE(link[0].at("time_s").get<double>(), sent.at("time_s").get<double>()) << link[0];
  }
  EXPECT_GE(run.insertion(0).at("total_motions").get<int>(), 4);
  expect_exact_increments(run, 1);
  // The line cannot come back by itself: the operator's reset must refuse, and the second
  // insertion must not move at all.
  EXPECT_EQ(run.insertion(1).at("result"), "stopped") << run.insertion(1).dump();
  EXPECT_EQ(run.insertion(1).at("total_motions").get<int>(), 0);
  EXPECT_NE(
      run.insertion(1).at("comment").get<std::string>().find("could not leave its safe state"),
      std::string::npos)
      << run.insertion(1).dump();  // the table's comment column
  EXPECT_EQ(simulator_status(run).at("sessions"), 1) << "VAL saw no second ALTER session";
  EXPECT_EQ(safety_trips(run), 1) << run.all_events();
  expect_knowledge_base_intact(run);
}

TEST(CampaignFaults, ASilentValStopsTheInsertionAndTheNextSessionRunsCleanly) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject val-silent@insertion=1,step=5");
  // The scheduler's silence timer (2.5 periods) raises the link fault; should the worker's
  // confirmation timeout (10 periods) see it first, the cause is the lost link.
  expect_safe_stop_then_resume(run, "val-silent", "alter_abort", {"alter_abort", "link_lost"});
  // VAL's silence belonged to that session (the controller cleared VAL's fault plan): the
  // second session started (VAL counts two handshakes) and stayed out of the safe state to
  // its end (the one trip above; no lost link after insertion 1).
  EXPECT_EQ(simulator_status(run).at("sessions"), 2);
  const auto lost = run.faults("link_event", "link_lost");
  EXPECT_LE(lost.size(), 1u) << run.all_events();
  for (const auto& f : lost) EXPECT_EQ(f.at("insertion"), 1) << f;
}

// ---- JR3 faults (cellsim's SENSOR command) ----

TEST(CampaignFaults, AFrozenSensorIsASensorFaultAndTheCellResumesAfterIt) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject sensor-freeze@insertion=1,step=5:200ms");
  const json sent = expect_injected(run, "sensor-freeze", 1);
  ASSERT_TRUE(sent.is_object());
  expect_safe_stop_then_resume(run, "sensor-freeze", "sensor_fault", {"sensor_fault"});
  // Latched, the cause trips again every sampler cycle until the reset: it is recorded once,
  // in insertion 1, with its flags in words (the counter that stopped) and as injected.
  ASSERT_EQ(run.count_faults("safety_trip"), 1) << run.all_events();
  const json trip = run.faults("safety_trip", "sensor_fault").at(0);
  EXPECT_EQ(trip.at("insertion"), 1) << trip;
  EXPECT_EQ(trip.at("injected"), true) << trip;
  const auto flags = trip.at("flags").get<std::vector<std::string>>();
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "stale"), 1) << trip;
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "count1_stopped"), 1) << trip;
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "sensor_fault_latched"), 1) << trip;
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "saturated"), 0) << trip;
  EXPECT_TRUE(trip.at("value").is_null()) << trip;  // a sensor trip's figure is its flags
  // Soon after the freeze was sent: the stale time (rac.toml's stale_cycles, at the simulated
  // sampler's rate) is a few milliseconds of simulated time.
  EXPECT_LE(trip.at("time_s").get<double>() - sent.at("time_s").get<double>(), 0.05) << trip;
  const int motions = run.insertion(0).at("total_motions").get<int>();
  EXPECT_GE(motions, 4);  // it stopped at the fault, not before...
  EXPECT_LE(motions, 5);  // ...and at once (the step in flight at most)
}

TEST(CampaignFaults, ASaturatedChannelIsReportedAsASensorFaultNotAForceLimit) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject saturate@insertion=1,step=5:fz");
  expect_safe_stop_then_resume(run, "saturate", "sensor_fault", {"sensor_fault"});
  // The rail reads ~100 lb: not a force, so no second, wrong cause.
  EXPECT_EQ(run.count_faults("safety_trip", "force_limit"), 0) << run.all_events();
  ASSERT_EQ(run.count_faults("safety_trip"), 1) << run.all_events();
  const json trip = run.faults("safety_trip", "sensor_fault").at(0);
  const auto flags = trip.at("flags").get<std::vector<std::string>>();
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "saturated"), 1) << trip;
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "stale"), 0) << trip;
  EXPECT_EQ(std::count(flags.begin(), flags.end(), "sensor_fault_latched"), 1) << trip;
  EXPECT_EQ(trip.at("injected"), true) << trip;
  EXPECT_TRUE(trip.at("value").is_null()) << trip;
  EXPECT_LE(run.insertion(0).at("total_motions").get<int>(), 5);
}

TEST(CampaignFaults, DriftIsReportedByTheNextBiasAndNeedsNoSafeState) {
  CampaignRun run;
  run_campaign(run, "--insertions 2 --inject drift@insertion=2:2lb");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  expect_injected(run, "drift", 2);
  EXPECT_EQ(run.insertion(0).at("comment").get<std::string>().find("bias moved"), std::string::npos)
      << run.insertion(0).dump();
  // The bias's move is reported in the table's comment column (the report has no field for it).
  const std::string comment = run.insertion(1).at("comment").get<std::string>();
  const auto at = comment.find("bias moved ");
  ASSERT_NE(at, std::string::npos) << run.insertion(1).dump();
  const double moved = std::stod(comment.substr(at + 11));
  EXPECT_NEAR(moved, 2.0, 0.3) << comment;  // beyond bias_drift_warn_lb = 0.25
  // Drift is reported, not a stop: the new bias takes it in and the insertion runs.
  EXPECT_EQ(safety_trips(run), 0) << run.all_events();
  EXPECT_TRUE(proper(run.insertion(0))) << run.insertion(0).dump();
  EXPECT_TRUE(proper(run.insertion(1))) << run.insertion(1).dump();
  expect_exact_increments(run, 2);
  expect_knowledge_base_intact(run);
}

TEST(CampaignFaults, DriftBeforeTheFirstBiasIsRefusedWithTheReason) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject drift@insertion=1:2lb");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("no earlier bias to compare with"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(run.dir / "report.json"));
}

// ---- the host's own worker ----

TEST(CampaignFaults, AnNncStallDelaysOneStepAndTheInsertionGoesOn) {
  CampaignRun run;
  run_campaign(run, "--insertions 1 --inject nnc-stall@insertion=1,step=2:100ms");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  expect_injected(run, "nnc-stall", 1);
  // The ALTER scheduler sends zero increments while the worker stalls: nothing to stop.
  EXPECT_EQ(safety_trips(run), 0) << run.all_events();
  EXPECT_EQ(run.report.at("alter").at("aborts").get<int>(), 0);
  EXPECT_TRUE(proper(run.insertion(0))) << run.insertion(0).dump();
  expect_exact_increments(run, 1);
  expect_knowledge_base_intact(run);
  // The stall is in the trace: step 2 took 100 ms (simulated) longer than step 3.
  std::istringstream csv(read_file(run.dir / "traces" / "insertion-001.csv"));
  std::string line;
  std::vector<double> t;
  std::getline(csv, line);
  while (std::getline(csv, line) && t.size() < 3)
    t.push_back(std::stod(line.substr(line.find(',') + 1)));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR((t[1] - t[0]) - (t[2] - t[1]), 0.1, 0.04) << t[0] << " " << t[1] << " " << t[2];
}
